#include "glint/flat_scene.h"

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <string>
#include <utility>

#include <Eigen/LU>

#include "face_order.h"
#include "sse_vec3.h"
#include "task_sync.h"

namespace glint {

namespace {

// Written out (not Eigen's product) to fix the order of operations: (m0*x + m1*y) + m2*z + m3.
Vec3 transform_point(const Eigen::Matrix4f& m, Vec3 p) {
    return {m(0, 0) * p.x + m(0, 1) * p.y + m(0, 2) * p.z + m(0, 3),
            m(1, 0) * p.x + m(1, 1) * p.y + m(1, 2) * p.z + m(1, 3),
            m(2, 0) * p.x + m(2, 1) * p.y + m(2, 2) * p.z + m(2, 3)};
}

Vec3 transform_normal(const Eigen::Matrix3f& m, Vec3 n) {
    return normalize({m(0, 0) * n.x + m(0, 1) * n.y + m(0, 2) * n.z,
                      m(1, 0) * n.x + m(1, 1) * n.y + m(1, 2) * n.z,
                      m(2, 0) * n.x + m(2, 1) * n.y + m(2, 2) * n.z});
}

// The box of n points, in parallel chunks (a min and max are exact in any order). In SSE:
// minps and maxps are Aabb::extend's ternaries, NaN included (sse_vec3.h says why).
Aabb box_of(const Vec3* points, std::size_t n) {
    constexpr std::size_t kChunk = 1 << 14;
    std::vector<Aabb> partial((n + kChunk - 1) / kChunk);
    parallel_for_index(partial.size(), [&](std::size_t c) {
        __m128 lo = sse::load(partial[c].lo), hi = sse::load(partial[c].hi);
        for (std::size_t i = c * kChunk; i < std::min(n, (c + 1) * kChunk); ++i) {
            const __m128 p = sse::load(points[i]);
            lo = _mm_min_ps(lo, p);
            hi = _mm_max_ps(hi, p);
        }
        sse::store(partial[c].lo, lo);
        sse::store(partial[c].hi, hi);
    }, 1);
    Aabb box;
    for (const Aabb& b : partial) box.extend(b);
    return box;
}

// The leaves' record of a triangle whose corners are in SSE registers: v0, e1 = v1 - v0,
// e2 = v2 - v0, the one statement of it that flattening and make_intersect_triangle share.
inline void store_intersect_triangle(IntersectTriangle& out, __m128 v0, __m128 v1,
                                     __m128 v2) {
    sse::store(out.v0, v0);
    sse::store(out.e1, _mm_sub_ps(v1, v0));
    sse::store(out.e2, _mm_sub_ps(v2, v0));
}

}  // namespace

FullTriangle make_full_triangle(Vec3 v0, Vec3 v1, Vec3 v2, Vec3 n0, Vec3 n1, Vec3 n2, Vec2 uv0,
                                Vec2 uv1, Vec2 uv2, std::uint32_t material) {
    const IntersectTriangle hit = make_intersect_triangle(v0, v1, v2);
    FullTriangle t;
    t.v0 = v0;
    t.v1 = v1;
    t.v2 = v2;
    t.e1 = hit.e1;
    t.e2 = hit.e2;
    t.ng = hit.normal();
    t.n0 = n0;
    t.n1 = n1;
    t.n2 = n2;
    t.uv0 = uv0;
    t.uv1 = uv1;
    t.uv2 = uv2;
    t.material = material;
    return t;
}

IntersectTriangle make_intersect_triangle(Vec3 v0, Vec3 v1, Vec3 v2) {
    IntersectTriangle t;
    store_intersect_triangle(t, sse::load(v0), sse::load(v1), sse::load(v2));
    return t;
}

// Where one triangle's attributes are: its mesh's face and the arrays it indexes.
struct FlatScene::Corners {
    const Mesh& mesh;
    std::array<std::uint32_t, 3> face;
    const Vec3* positions;  // world space
    const Vec3* normals;
    std::uint32_t material;
};

std::size_t FlatScene::instance_of(std::uint32_t id) const {
    if (!scene || id >= size()) {
        throw std::out_of_range("no instance holds triangle " + std::to_string(id));
    }
    const auto after = std::upper_bound(
        instances.begin(), instances.end(), id,
        [](std::uint32_t i, const FlatInstance& instance) { return i < instance.first_id; });
    return static_cast<std::size_t>(after - instances.begin()) - 1;
}

FlatScene::Corners FlatScene::corners(std::uint32_t id) const {
    const std::size_t k = instance_of(id);
    const Mesh& mesh = scene->meshes[scene->instances[k].mesh];
    return {mesh, mesh.faces[id - instances[k].first_id], world_positions(k), world_normals(k),
            instances[k].material};
}

const Vec3* FlatScene::world_positions(std::size_t k) const {
    const std::size_t offset = instances[k].world_offset;
    if (offset == FlatInstance::kOwnVertices) {
        return scene->meshes[scene->instances[k].mesh].positions.data();
    }
    return world_vertices.data() + offset;
}

const Vec3* FlatScene::world_normals(std::size_t k) const {
    const Mesh& mesh = scene->meshes[scene->instances[k].mesh];
    const std::size_t offset = instances[k].world_offset;
    if (offset == FlatInstance::kOwnVertices) return mesh.normals.data();
    return world_vertices.data() + offset + mesh.positions.size();
}

FullTriangle FlatScene::full(std::uint32_t id) const {
    const Corners c = corners(id);
    const auto [a, b, d] = c.face;
    return make_full_triangle(c.positions[a], c.positions[b], c.positions[d], c.normals[a],
                              c.normals[b], c.normals[d], c.mesh.texcoords[a],
                              c.mesh.texcoords[b], c.mesh.texcoords[d], c.material);
}

std::array<Vec3, 3> FlatScene::vertices(std::uint32_t id) const {
    const Corners c = corners(id);
    return {c.positions[c.face[0]], c.positions[c.face[1]], c.positions[c.face[2]]};
}

// The instance alone: DrawRay packing asks this of every hit before it builds any.
std::uint32_t FlatScene::material(std::uint32_t id) const {
    return instances[instance_of(id)].material;
}

void flatten(const Scene& scene, FlatScene& out, RecordOrder order) {
    // The records go into the storage of the frame before last, not over the last frame's,
    // which the tracer's threads have just read: where they ran on CPUs that share no cache
    // (this project's 2-CPU machines in their slow spells, it seems), a line written over
    // must first be taken from the other CPU, and a flatten right after a 2-thread trace of the
    // full dragon took half as long again as one right after another flatten. With two
    // storages its 2-thread frames ran a few percent faster, and 1-thread frames did not
    // change (docs/tracer.md, "Two storages for the flattened records").
    std::swap(out.triangles, out.spare_triangles_);
    std::swap(out.intersect, out.spare_intersect_);
    const std::size_t count = scene.triangle_count();
    out.triangles.resize(count);
    out.intersect.resize(count);
    out.materials = scene.materials;
    out.scene = &scene;

    // Each mesh's face order, and where each triangle's record goes, unless the meshes and
    // instances are those of the last call.
    out.face_orders_.resize(scene.meshes.size());
    bool orders_changed = false;
    for (std::size_t m = 0; m < scene.meshes.size(); ++m) {
        const Mesh& mesh = scene.meshes[m];
        FlatScene::FaceOrder& known = out.face_orders_[m];
        if (known.faces != mesh.faces.data() || known.count != mesh.faces.size() ||
            known.kind != order) {
            known = {mesh.faces.data(), mesh.faces.size(), order, {}};
            if (order == RecordOrder::spatial) {
                known.order = spatial_face_order(mesh);
            } else {
                known.order.resize(mesh.faces.size());
                std::iota(known.order.begin(), known.order.end(), 0u);
            }
            orders_changed = true;
        }
    }
    std::vector<std::size_t> meshes(scene.instances.size());
    for (std::size_t k = 0; k < meshes.size(); ++k) meshes[k] = scene.instances[k].mesh;
    const bool layout_changed = orders_changed || meshes != out.laid_out_meshes_ ||
                                out.prims.size() != count;

    // Where each instance's triangles and world-space vertices go, before any is written.
    out.instances.resize(scene.instances.size());
    std::size_t first_id = 0, world_size = 0;
    for (std::size_t k = 0; k < scene.instances.size(); ++k) {
        const Instance& inst = scene.instances[k];
        const Mesh& mesh = scene.meshes[inst.mesh];
        out.instances[k].first_id = static_cast<std::uint32_t>(first_id);
        out.instances[k].material = inst.material;
        out.instances[k].world_offset = FlatInstance::kOwnVertices;
        if (!inst.transform.isIdentity(0.0f)) {
            out.instances[k].world_offset = world_size;
            world_size += 2 * mesh.positions.size();
        }
        first_id += mesh.faces.size();
    }
    if (out.world_vertices.size() < world_size) out.world_vertices.resize(world_size);

    // World-space vertices first, and the box of them all, which the compact records'
    // grid covers.
    Aabb box;
    for (std::size_t k = 0; k < scene.instances.size(); ++k) {
        const Instance& inst = scene.instances[k];
        const Mesh& mesh = scene.meshes[inst.mesh];
        const std::size_t offset = out.instances[k].world_offset;
        if (offset != FlatInstance::kOwnVertices) {
            // Each vertex once (a mesh's vertices are shared by about six faces each); the
            // values are those a per-corner transform would give.
            const Eigen::Matrix4f& m = inst.transform;
            const std::size_t n = mesh.positions.size();
            Vec3* world = out.world_vertices.data() + offset;
            const Eigen::Matrix3f normal_matrix = m.topLeftCorner<3, 3>().inverse().transpose();
            parallel_for_index(n, [&](std::size_t v) {
                world[v] = transform_point(m, mesh.positions[v]);
                world[n + v] = transform_normal(normal_matrix, mesh.normals[v]);
            }, 4096);
        }
        box.extend(box_of(out.world_positions(k), mesh.positions.size()));
    }
    out.grid = TriangleGrid::covering(box);

    if (layout_changed) {
        out.prims.resize(count);
        out.records.resize(count);
        for (std::size_t k = 0; k < scene.instances.size(); ++k) {
            const std::vector<std::uint32_t>& faces = out.face_orders_[meshes[k]].order;
            const std::uint32_t base = out.instances[k].first_id;
            for (std::size_t r = 0; r < faces.size(); ++r) {
                const auto record = static_cast<std::uint32_t>(base + r);
                out.prims[record] = base + faces[r];
                out.records[base + faces[r]] = record;
            }
        }
        out.laid_out_meshes_ = std::move(meshes);
    }

    // Each face's two records, record by record. A face's corners lie anywhere in the mesh's
    // vertices, so the loop asks for those of the face kFacesAhead records on; and the
    // corners stay in SSE registers from their loads to the stores (sse_vec3.h). With both,
    // and box_of in SSE too, the full dragon flattened in 6.3 instead of 9.6 ms at one
    // thread. In a spatial order the faces themselves are read out of their listed order,
    // so the loop asks for the face twice as far on too: without that, flattening the full
    // dragon took 12.1 ms instead of 6.2 (5.1 by id; a throwaway probe, one thread).
    constexpr std::size_t kFacesAhead = 24;
    IntersectTriangle* const intersect = out.intersect.data();
    Triangle* const triangles = out.triangles.data();
    const TriangleGrid grid = out.grid;
    for (std::size_t k = 0; k < scene.instances.size(); ++k) {
        const std::size_t mesh = scene.instances[k].mesh;
        const std::vector<std::array<std::uint32_t, 3>>& faces = scene.meshes[mesh].faces;
        const std::uint32_t* face_at = out.face_orders_[mesh].order.data();
        const Vec3* positions = out.world_positions(k);
        const std::uint32_t base = out.instances[k].first_id;
        parallel_for_index(faces.size(), [&](std::size_t r) {
            if (r + 2 * kFacesAhead < faces.size()) {
                __builtin_prefetch(&faces[face_at[r + 2 * kFacesAhead]]);
            }
            if (r + kFacesAhead < faces.size()) {
                for (const std::uint32_t v : faces[face_at[r + kFacesAhead]]) {
                    __builtin_prefetch(positions + v);
                }
            }
            const auto& face = faces[face_at[r]];
            const auto record = static_cast<std::uint32_t>(base + r);
            const __m128 v0 = sse::load(positions[face[0]]), v1 = sse::load(positions[face[1]]),
                         v2 = sse::load(positions[face[2]]);
            store_intersect_triangle(intersect[record], v0, v1, v2);
            triangles[record] = grid.triangle(v0, v1, v2, record);
        }, 4096);
    }
}

}  // namespace glint
