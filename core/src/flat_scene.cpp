#include "glint/flat_scene.h"

#include <Eigen/LU>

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

}  // namespace

FullTriangle make_full_triangle(Vec3 v0, Vec3 v1, Vec3 v2, Vec3 n0, Vec3 n1, Vec3 n2, Vec2 uv0,
                                Vec2 uv1, Vec2 uv2, std::uint32_t material) {
    FullTriangle t;
    t.v0 = v0;
    t.v1 = v1;
    t.v2 = v2;
    t.e1 = v1 - v0;
    t.e2 = v2 - v0;
    t.ng = cross(t.e1, t.e2);
    t.n0 = n0;
    t.n1 = n1;
    t.n2 = n2;
    t.uv0 = uv0;
    t.uv1 = uv1;
    t.uv2 = uv2;
    t.material = material;
    return t;
}

Triangle make_triangle(const FullTriangle& full, std::uint32_t id) {
    Triangle t;
    t.bounds.extend(full.v0);
    t.bounds.extend(full.v1);
    t.bounds.extend(full.v2);
    t.id = id;
    return t;
}

void flatten(const Scene& scene, FlatScene& out) {
    const std::size_t count = scene.triangle_count();
    out.triangles.resize(count);
    out.full.resize(count);
    out.materials = scene.materials;

    std::size_t base = 0;
    for (const Instance& inst : scene.instances) {
        const Mesh& mesh = scene.meshes[inst.mesh];
        const Eigen::Matrix4f& m = inst.transform;
        const bool identity = m.isIdentity(0.0f);
        const Vec3* positions = mesh.positions.data();
        const Vec3* normals = mesh.normals.data();
        if (!identity) {
            // Each vertex once (a mesh's vertices are shared by about six faces each); the
            // values are those a per-corner transform would give.
            const std::size_t n = mesh.positions.size();
            if (out.world_vertices.size() < 2 * n) out.world_vertices.resize(2 * n);
            Vec3* world = out.world_vertices.data();
            const Eigen::Matrix3f normal_matrix = m.topLeftCorner<3, 3>().inverse().transpose();
            parallel_for_index(n, [&](std::size_t v) {
                world[v] = transform_point(m, mesh.positions[v]);
                world[n + v] = transform_normal(normal_matrix, mesh.normals[v]);
            }, 4096);
            positions = world;
            normals = world + n;
        }
        parallel_for_index(mesh.faces.size(), [&](std::size_t f) {
            const auto& face = mesh.faces[f];
            const auto id = static_cast<std::uint32_t>(base + f);
            out.full[id] = make_full_triangle(
                positions[face[0]], positions[face[1]], positions[face[2]], normals[face[0]],
                normals[face[1]], normals[face[2]], mesh.texcoords[face[0]],
                mesh.texcoords[face[1]], mesh.texcoords[face[2]], inst.material);
            out.triangles[id] = make_triangle(out.full[id], id);
        }, 4096);
        base += mesh.faces.size();
    }
}

}  // namespace glint
