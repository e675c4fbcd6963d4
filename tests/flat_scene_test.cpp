// flatten and FlatScene: each triangle id's records against its instance's face in world
// space, computed here independently of flatten.

#include <gtest/gtest.h>

#include <array>
#include <bit>
#include <cmath>
#include <numeric>
#include <random>
#include <stdexcept>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "face_order.h"
#include "glint/dacrt.h"
#include "glint/flat_scene.h"
#include "test_support.h"

namespace glint {
namespace {

Mesh random_mesh(std::size_t vertices, std::size_t faces, std::uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
    Mesh mesh;
    for (std::size_t v = 0; v < vertices; ++v) {
        mesh.positions.push_back({unit(rng), unit(rng), unit(rng)});
        mesh.normals.push_back(normalize(Vec3{unit(rng), unit(rng), unit(rng)}));
        mesh.texcoords.push_back({unit(rng), unit(rng)});
    }
    for (std::size_t f = 0; f < faces; ++f) {
        mesh.faces.push_back({static_cast<std::uint32_t>(rng() % vertices),
                              static_cast<std::uint32_t>(rng() % vertices),
                              static_cast<std::uint32_t>(rng() % vertices)});
    }
    return mesh;
}

// Three meshes, one without faces, under four instances: the identity, a rotation with a
// non-uniform scale and a translation (of a mesh with faces, then of the empty one), and a
// shear.
Scene instanced_scene() {
    Scene scene;
    scene.meshes = {random_mesh(50, 80, 1), random_mesh(30, 40, 2), Mesh{}};
    scene.materials.resize(4);
    Eigen::Affine3f rotated = Eigen::Translation3f(1, -2, 3) *
                              Eigen::AngleAxisf(0.7f, Eigen::Vector3f(1, 2, 3).normalized()) *
                              Eigen::Scaling(2.0f, 0.5f, 1.5f);
    Eigen::Matrix4f sheared = Eigen::Matrix4f::Identity();
    sheared(0, 1) = 0.8f;
    sheared(2, 3) = -4.0f;
    scene.instances = {{0, 3, Eigen::Matrix4f::Identity()},
                       {1, 1, rotated.matrix()},
                       {2, 2, rotated.matrix()},
                       {0, 2, sheared}};
    return scene;
}

Vec3 to_vec(const Eigen::Vector3f& v) { return {v.x(), v.y(), v.z()}; }

void expect_near(Vec3 got, Vec3 want, const char* what, std::uint32_t id) {
    EXPECT_NEAR(got.x, want.x, 1e-5f) << what << " of triangle " << id;
    EXPECT_NEAR(got.y, want.y, 1e-5f) << what << " of triangle " << id;
    EXPECT_NEAR(got.z, want.z, 1e-5f) << what << " of triangle " << id;
}

bool same_bits(Vec3 a, Vec3 b) {
    return std::bit_cast<std::uint32_t>(a.x) == std::bit_cast<std::uint32_t>(b.x) &&
           std::bit_cast<std::uint32_t>(a.y) == std::bit_cast<std::uint32_t>(b.y) &&
           std::bit_cast<std::uint32_t>(a.z) == std::bit_cast<std::uint32_t>(b.z);
}

// Every id's records: full() is its instance's face transformed to world space, and the
// per-frame records the tracer reads hold exactly full()'s bits. The records of an
// instance's triangles are its own range of records, in its mesh's spatial face order or in
// id order, as `order` says.
void expect_flattened(const Scene& scene, const FlatScene& flat,
                      RecordOrder order = RecordOrder::spatial) {
    ASSERT_EQ(flat.size(), scene.triangle_count());
    ASSERT_TRUE(flat.tables_agree());
    std::uint32_t id = 0;
    for (const Instance& inst : scene.instances) {
        const Mesh& mesh = scene.meshes[inst.mesh];
        std::vector<std::uint32_t> faces(mesh.faces.size());
        std::iota(faces.begin(), faces.end(), 0u);
        if (order == RecordOrder::spatial) faces = spatial_face_order(mesh);
        for (std::size_t r = 0; r < faces.size(); ++r) {
            ASSERT_EQ(flat.prims[id + r], id + faces[r]) << "record " << id + r;
        }
        const Eigen::Affine3f m(inst.transform);
        const Eigen::Matrix3f normal_matrix = m.linear().inverse().transpose();
        for (const auto& face : mesh.faces) {
            const FullTriangle t = flat.full(id);
            const Vec3 v[3] = {t.v0, t.v1, t.v2}, n[3] = {t.n0, t.n1, t.n2};
            const Vec2 uv[3] = {t.uv0, t.uv1, t.uv2};
            for (int k = 0; k < 3; ++k) {
                const Vec3 p = mesh.positions[face[k]], nn = mesh.normals[face[k]];
                expect_near(v[k], to_vec(m * Eigen::Vector3f(p.x, p.y, p.z)), "vertex", id);
                const Eigen::Vector3f normal = normal_matrix * Eigen::Vector3f(nn.x, nn.y, nn.z);
                expect_near(n[k], to_vec(normal.normalized()), "normal", id);
                EXPECT_EQ(uv[k].x, mesh.texcoords[face[k]].x);
                EXPECT_EQ(uv[k].y, mesh.texcoords[face[k]].y);
            }
            EXPECT_EQ(t.material, inst.material);
            EXPECT_EQ(flat.material(id), inst.material);

            const std::uint32_t record = flat.records[id];
            ASSERT_LT(record, flat.size());
            EXPECT_EQ(flat.prims[record], id);
            const IntersectTriangle& hit = flat.intersect[record];
            EXPECT_TRUE(same_bits(hit.v0, t.v0) && same_bits(hit.e1, t.e1) &&
                        same_bits(hit.e2, t.e2) && same_bits(hit.normal(), t.ng))
                << "the leaves' record of triangle " << id;
            EXPECT_TRUE(same_bits(t.e1, t.v1 - t.v0) && same_bits(t.e2, t.v2 - t.v0) &&
                        same_bits(t.ng, cross(t.e1, t.e2)));
            const std::array<Vec3, 3> corners = flat.vertices(id);
            EXPECT_TRUE(same_bits(corners[0], t.v0) && same_bits(corners[1], t.v1) &&
                        same_bits(corners[2], t.v2));
            Aabb box;
            for (const Vec3& corner : v) box.extend(corner);
            const Triangle& compact = flat.triangles[record];
            const Triangle expected = flat.grid.triangle(v[0], v[1], v[2], record);
            EXPECT_EQ(compact.id, record);
            EXPECT_TRUE(compact.lo == expected.lo && compact.hi == expected.hi);
            const Aabb world = flat.grid.world_box(compact.grid_box());
            EXPECT_TRUE(world.lo.x <= box.lo.x && world.lo.y <= box.lo.y &&
                        world.lo.z <= box.lo.z && world.hi.x >= box.hi.x &&
                        world.hi.y >= box.hi.y && world.hi.z >= box.hi.z)
                << "the grid box of triangle " << id << " does not hold it";
            ++id;
        }
    }
}

TEST(FlatScene, EachTriangleIsItsInstancesFaceInWorldSpace) {
    const Scene scene = instanced_scene();
    ASSERT_NO_THROW(validate(scene));
    expect_flattened(scene, testing::flat_of(scene));
}

// Either record order, and a change of order on the same FlatScene, lays the records out
// anew; the trace's hits are the same.
TEST(FlatScene, LaysOutRecordsInEitherOrder) {
    const Scene scene = instanced_scene();
    FlatScene flat;
    std::vector<std::vector<Hit>> hits;
    const std::vector<Ray> rays = testing::random_rays(2000, 5, 6.0f);
    for (const RecordOrder order : {RecordOrder::spatial, RecordOrder::by_id,
                                    RecordOrder::spatial}) {
        flatten(scene, flat, order);
        expect_flattened(scene, flat, order);
        hits.emplace_back(rays.size());
        trace_dacrt(flat, rays, hits.back());
    }
    EXPECT_NE(hits[0], std::vector<Hit>(rays.size())) << "some rays should hit";
    EXPECT_TRUE(testing::hits_identical(hits[0], hits[1]));
    EXPECT_TRUE(testing::hits_identical(hits[0], hits[2]));
}

TEST(FlatScene, FollowsMovedInstancesFrameAfterFrame) {
    Scene scene = instanced_scene();
    FlatScene flat;
    flatten(scene, flat);
    const Vec3 before = flat.full(80).v0;  // the rotated instance's first triangle
    for (int frame = 0; frame < 3; ++frame) {
        // The identity instance starts moving, the rotated one stops: the world-space vertex
        // storage is laid out anew each frame, reusing its memory.
        scene.instances[0].transform(1, 3) += 0.5f;
        scene.instances[1].transform = frame == 0 ? Eigen::Matrix4f::Identity()
                                                  : scene.instances[3].transform;
        flatten(scene, flat);
        expect_flattened(scene, flat);
    }
    EXPECT_FALSE(same_bits(flat.full(80).v0, before));
}

// Each frame's records go where the frame before last put them (not over the last frame's,
// which the tracer's threads read last), and a frame with fewer or more triangles than
// that one still holds exactly its own.
TEST(FlatScene, FramesTakeTurnsWithTwoStorages) {
    Scene scene = instanced_scene();
    const std::vector<Instance> all = scene.instances;
    FlatScene flat;
    std::vector<const IntersectTriangle*> storage;
    for (int frame = 0; frame < 7; ++frame) {
        scene.instances = all;
        if (frame == 2 || frame == 5) scene.instances.pop_back();  // fewer triangles
        scene.instances[1].transform(0, 3) += 0.25f;
        flatten(scene, flat);
        expect_flattened(scene, flat);
        storage.push_back(flat.intersect.data());
    }
    EXPECT_NE(storage[0], storage[1]);
    for (std::size_t frame = 2; frame < storage.size(); ++frame) {
        EXPECT_EQ(storage[frame], storage[frame - 2]) << "frame " << frame;
    }
}

TEST(FlatScene, IdsNoInstanceHoldsAreErrors) {
    const Scene scene = instanced_scene();
    const FlatScene flat = testing::flat_of(scene);
    EXPECT_THROW(flat.full(static_cast<std::uint32_t>(flat.size())), std::out_of_range);
    EXPECT_THROW(flat.material(~0u), std::out_of_range);
    // A FlatScene assembled for the tracer alone has no scene behind it.
    const FlatScene soup = testing::make_soup(testing::SoupKind::uniform, 10, 1);
    EXPECT_THROW(soup.full(0), std::out_of_range);
    EXPECT_THROW(soup.vertices(0), std::out_of_range);
}

// A FlatScene refers to its scene, so flattening a temporary does not compile.
template <typename S>
concept Flattens = requires(S&& scene, FlatScene& out) { flatten(std::forward<S>(scene), out); };
static_assert(Flattens<const Scene&> && Flattens<Scene&>);
static_assert(!Flattens<Scene> && !Flattens<const Scene>);

}  // namespace
}  // namespace glint
