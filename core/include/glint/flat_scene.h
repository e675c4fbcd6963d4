#pragma once
// The tracer's input, rebuilt from the scene every frame (nothing is cached between frames).

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "glint/scene.h"
#include "glint/triangle.h"
#include "glint/triangle_grid.h"

namespace glint {

/// Where one instance's triangles sit in a FlatScene: ids from first_id up to the next
/// instance's first_id.
struct FlatInstance {
    std::uint32_t first_id = 0;
    std::uint32_t material = 0;
    /// Offset of its world-space positions in FlatScene::world_vertices (its normals follow
    /// them), or kOwnVertices when its transform is the identity and the mesh's are used.
    std::size_t world_offset = 0;

    static constexpr std::size_t kOwnVertices = ~std::size_t{0};
};

/// How flatten lays out the records of each mesh's triangles: in the spatial order of its
/// faces (face_order.h), which makes the tracer's frames faster (docs/tracer.md, "Records in
/// a spatial order"), or in id order, as the faces are listed. The hits are the same.
enum class RecordOrder { spatial, by_id };

/// The scene's triangles as the tracer reads them. Their records are not in the order of
/// their ids (Hit::prim, which follow the scene's instances and faces): flatten lays out each
/// mesh's faces in a spatial order, so that the triangles of a node, and of a leaf, have
/// records near each other in memory (docs/tracer.md, "Records in a spatial order"). Record r
/// is triangles[r], intersect[r] and prims[r]; records maps an id back.
struct FlatScene {
    std::vector<Triangle> triangles;           // compact records; triangles[r].id == r
    TriangleGrid grid;                         // what their boxes count in
    std::vector<IntersectTriangle> intersect;  // by record: what the leaves read
    std::vector<std::uint32_t> prims;          // by record: its triangle's id
    std::vector<std::uint32_t> records;        // by triangle id: its record
    std::vector<Material> materials;

    /// The scene given to flatten, one record per scene instance, and each transformed
    /// instance's world-space vertices (positions, then normals), each transformed once for
    /// all its faces. full() reads them: the scene must outlive that use, unchanged.
    const Scene* scene = nullptr;
    std::vector<FlatInstance> instances;
    std::vector<Vec3> world_vertices;

    std::size_t size() const { return intersect.size(); }
    /// Whether triangles, intersect, prims and records have one entry a triangle, as the
    /// tracers require (they check only this; flatten makes each a permutation too).
    bool tables_agree() const {
        return triangles.size() == size() && prims.size() == size() && records.size() == size();
    }

    /// Everything about triangle `id`, with the bits that flattening it whole would give.
    /// Throws std::out_of_range for an id that no instance of the scene holds (a FlatScene
    /// assembled without a scene holds none).
    FullTriangle full(std::uint32_t id) const;
    /// Its world-space corners v0, v1, v2 and its material alone (same exceptions).
    std::array<Vec3, 3> vertices(std::uint32_t id) const;
    std::uint32_t material(std::uint32_t id) const;

    /// The world-space positions of instances[k]'s mesh's vertices, which its faces index
    /// (normals: the same with world_normals).
    const Vec3* world_positions(std::size_t k) const;
    const Vec3* world_normals(std::size_t k) const;

private:
    friend void flatten(const Scene& scene, FlatScene& out, RecordOrder order);
    // The records' other storage, which the frame before last wrote (flatten says why).
    std::vector<Triangle> spare_triangles_;
    std::vector<IntersectTriangle> spare_intersect_;
    // Each mesh's face order, computed when flatten first meets the mesh (its faces'
    // storage and count) in that RecordOrder, and the instances' meshes that prims and
    // records were laid out for. Any order gives the same hits (a mesh changed in place
    // keeps its old order, which only reads less locally).
    struct FaceOrder {
        const void* faces = nullptr;
        std::size_t count = 0;
        RecordOrder kind = RecordOrder::by_id;
        std::vector<std::uint32_t> order;
    };
    std::vector<FaceOrder> face_orders_;
    std::vector<std::size_t> laid_out_meshes_;

    struct Corners;
    std::size_t instance_of(std::uint32_t id) const;
    Corners corners(std::uint32_t id) const;
};

/// Flattens `scene` into `out`, reusing its storage: the records go where the call before
/// last put them, so that a FlatScene flattened every frame holds two frames' storage.
/// Triangle ids follow instance order, then face order within each instance's mesh; the
/// records of an instance's triangles are its own range, laid out in `order`. `out` refers
/// to `scene` (FlatScene::full), so a temporary scene is refused.
void flatten(const Scene& scene, FlatScene& out, RecordOrder order = RecordOrder::spatial);
void flatten(const Scene&& scene, FlatScene& out, RecordOrder order = RecordOrder::spatial) =
    delete;

/// Builds the records of one triangle from world-space attributes.
FullTriangle make_full_triangle(Vec3 v0, Vec3 v1, Vec3 v2, Vec3 n0, Vec3 n1, Vec3 n2, Vec2 uv0,
                                Vec2 uv1, Vec2 uv2, std::uint32_t material);
IntersectTriangle make_intersect_triangle(Vec3 v0, Vec3 v1, Vec3 v2);

}  // namespace glint
