#pragma once
// The tracer's input, rebuilt from the scene every frame (nothing is cached between frames).

#include <vector>

#include "glint/scene.h"
#include "glint/triangle.h"

namespace glint {

struct FlatScene {
    std::vector<Triangle> triangles;  // compact records, triangles[i].id == i after flatten
    std::vector<FullTriangle> full;   // indexed by triangle id
    std::vector<Material> materials;

    /// flatten's scratch, kept so that a frame allocates nothing: an instance's vertices
    /// (positions, then normals) in world space, each transformed once for all its faces.
    std::vector<Vec3> world_vertices;

    std::size_t size() const { return full.size(); }
};

/// Flattens `scene` into `out`, reusing its storage. Triangle ids follow instance order, then
/// face order within each instance's mesh.
void flatten(const Scene& scene, FlatScene& out);

/// Builds both records of one triangle from world-space attributes.
FullTriangle make_full_triangle(Vec3 v0, Vec3 v1, Vec3 v2, Vec3 n0, Vec3 n1, Vec3 n2, Vec2 uv0,
                                Vec2 uv1, Vec2 uv2, std::uint32_t material);
Triangle make_triangle(const FullTriangle& full, std::uint32_t id);

}  // namespace glint
