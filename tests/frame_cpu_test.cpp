// The CPU stages of the GL frame, without GL: half floats, G-buffer rays, interlacing,
// bounces and DrawRay packing.

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <random>
#include <set>

#include <tbb/task_arena.h>

#include "glint/builtin_scenes.h"
#include "glint/camera_matrices.h"
#include "glint/camera_rays.h"
#include "glint/dacrt.h"
#include "glint/draw_ray.h"
#include "glint/half.h"
#include "glint/oracle.h"
#include "glint/reflection_rays.h"
#include "test_support.h"

namespace glint {
namespace {

TEST(Half, EveryHalfSurvivesTheRoundTrip) {
    for (std::uint32_t h = 0; h < 65536; ++h) {
        const float f = half_to_float(static_cast<std::uint16_t>(h));
        if (std::isnan(f)) {
            EXPECT_TRUE(std::isnan(half_to_float(float_to_half(f)))) << h;
            continue;
        }
        EXPECT_EQ(float_to_half(f), h) << "half 0x" << std::hex << h;
    }
}

TEST(Half, FloatsRoundToNearestEven) {
    // 2049 lies halfway between the halves 2048 and 2050: the even mantissa wins.
    EXPECT_EQ(half_to_float(float_to_half(2049.0f)), 2048.0f);
    EXPECT_EQ(half_to_float(float_to_half(2051.0f)), 2052.0f);
    EXPECT_EQ(half_to_float(float_to_half(65519.0f)), 65504.0f);
    EXPECT_TRUE(std::isinf(half_to_float(float_to_half(65520.0f))));
    EXPECT_EQ(half_to_float(float_to_half(std::ldexp(1.0f, -25))), 0.0f);  // tie to even: 0
    EXPECT_EQ(half_to_float(float_to_half(std::ldexp(1.5f, -25))), std::ldexp(1.0f, -24));
    // Against the nearest of the two neighbouring halves, on random floats in half's range.
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> dist(-60000.0f, 60000.0f);
    for (int i = 0; i < 100000; ++i) {
        const float f = dist(rng) * std::ldexp(1.0f, -static_cast<int>(rng() % 30));
        const float h = half_to_float(float_to_half(f));
        const std::uint16_t bits = float_to_half(f);
        const float up = half_to_float(static_cast<std::uint16_t>(bits + 1));
        const float down = half_to_float(static_cast<std::uint16_t>(bits - 1));
        // Neighbours by bit pattern; across zero or past infinity they are NaN: skip those.
        if (!std::isnan(up)) {
            EXPECT_LE(std::fabs(h - f), std::fabs(up - f)) << f;
        }
        if (!std::isnan(down)) {
            EXPECT_LE(std::fabs(h - f), std::fabs(down - f)) << f;
        }
    }
}

TEST(DrawRayPacking, Snorm10RoundTripsWithinHalfAStep) {
    std::mt19937 rng(3);
    std::normal_distribution<float> g;
    for (int i = 0; i < 10000; ++i) {
        const Vec3 n = normalize({g(rng), g(rng), g(rng)});
        const Vec3 back = unpack_snorm10x3(pack_snorm10x3(n));
        for (int a = 0; a < 3; ++a) EXPECT_NEAR(back[a], n[a], 0.5f / 511.0f + 1e-6f);
        EXPECT_EQ(pack_snorm10x3(n) >> 30, 0u);  // the padding bits stay clear
    }
}

// A G-buffer written by hand: a floor plane y = 0 seen by a camera, as the GL pass would
// store it (view-space normal remapped to unorm16, view-space position as halves).
struct SyntheticGBuffer {
    int width = 48, height = 27;
    std::vector<std::uint16_t> normals, positions;
    std::vector<Vec3> view_points;  // exact, per pixel; NaN where no floor
    Camera camera;

    SyntheticGBuffer() {
        camera.eye = {0, 2, 5};
        camera.target = {0, 0.5f, 0};
        camera.width = 1280;
        camera.height = 720;
        const CameraBasis b = make_camera_basis(camera);
        const Vec3 floor_normal_view = {dot(b.right, Vec3{0, 1, 0}), dot(b.up, Vec3{0, 1, 0}),
                                        -dot(b.forward, Vec3{0, 1, 0})};
        const std::size_t pixels = static_cast<std::size_t>(width) * height;
        normals.assign(pixels * 4, 0);
        positions.assign(pixels * 3, 0);
        view_points.assign(pixels, Vec3{NAN, NAN, NAN});
        for (int y = 0; y < height; ++y) {
            for (int x = 0; x < width; ++x) {
                const Vec3 d = view_pixel_direction(b, x, y, width, height);
                const Vec3 dw = view_to_world_direction(b, d);
                if (!(dw.y < 0)) continue;  // the pixel sees no floor
                const float t = -b.eye.y / dw.y;
                const Vec3 p = d * t;
                const std::size_t i = static_cast<std::size_t>(y) * width + x;
                view_points[i] = p;
                for (int a = 0; a < 3; ++a) {
                    normals[4 * i + a] = static_cast<std::uint16_t>(
                        std::lround((floor_normal_view[a] * 0.5f + 0.5f) * 65535.0f));
                    positions[3 * i + a] = float_to_half(p[a]);
                }
                normals[4 * i + 3] = (x % 5 == 0) ? 0 : 65535;  // every fifth column is matte
            }
        }
    }
    GBufferView view() const { return {width, height, normals, positions}; }
    bool reflective(std::size_t i) const {
        return !std::isnan(view_points[i].x) && normals[4 * i + 3] == 65535;
    }
};

TEST(GBufferRays, OneWorldSpaceReflectionRayPerReflectivePixel) {
    const SyntheticGBuffer g;
    const CameraBasis b = make_camera_basis(g.camera);
    RayBatch batch;
    gbuffer_reflection_rays(g.view(), g.camera, {}, batch);
    std::size_t expected = 0;
    for (std::size_t i = 0; i < g.view_points.size(); ++i) expected += g.reflective(i) ? 1 : 0;
    ASSERT_EQ(batch.rays.size(), expected);
    ASSERT_EQ(batch.surface_points.size(), expected);
    for (std::size_t k = 0; k < batch.rays.size(); ++k) {
        const Ray& r = batch.rays[k];
        ASSERT_TRUE(g.reflective(r.id));
        const Vec3 exact = view_to_world_point(b, g.view_points[r.id]);
        // The surface point lies on the floor (half precision) and on the pixel's own ray.
        const Vec3 s = batch.surface_points[k];
        EXPECT_NEAR(s.y, 0.0f, 2e-3f * length(exact - b.eye));
        const Vec3 along = normalize(s - b.eye), pixel_ray = normalize(exact - b.eye);
        EXPECT_GT(dot(along, pixel_ray), 1.0f - 1e-6f);
        // The origin is just above the floor; the direction is the mirror image of the view ray.
        EXPECT_GT(r.origin.y, 0.0f);
        const Vec3 d = normalize(r.direction);
        EXPECT_NEAR(d.y, -pixel_ray.y, 2e-4f);
        EXPECT_NEAR(d.x, pixel_ray.x, 2e-4f);
        EXPECT_NEAR(d.z, pixel_ray.z, 2e-4f);
        EXPECT_EQ(r.tnear, 0.0f);
        EXPECT_EQ(r.tfar, kInfinity);
    }
}

TEST(GBufferRays, SkipsPixelsThatAreNotFinite) {
    SyntheticGBuffer g;
    RayBatch all;
    gbuffer_reflection_rays(g.view(), g.camera, {}, all);
    ASSERT_FALSE(all.rays.empty());
    const std::uint32_t victim = all.rays.front().id;
    g.positions[3 * victim + 2] = 0x7E00;  // NaN depth
    RayBatch fewer;
    gbuffer_reflection_rays(g.view(), g.camera, {}, fewer);
    EXPECT_EQ(fewer.rays.size() + 1, all.rays.size());
    for (const Ray& r : fewer.rays) EXPECT_NE(r.id, victim);
}

TEST(GBufferRays, InterlacingCoversEveryPixelOnceInNFrames) {
    const SyntheticGBuffer g;
    RayBatch all;
    gbuffer_reflection_rays(g.view(), g.camera, {}, all);
    for (int n : {2, 3, 4, 7}) {
        std::multiset<std::uint32_t> seen;
        for (int phase = 0; phase < n; ++phase) {
            RayBatch part;
            gbuffer_reflection_rays(g.view(), g.camera, {n, phase}, part);
            EXPECT_LE(part.rays.size(), all.rays.size() / n + g.width) << n;
            for (const Ray& r : part.rays) seen.insert(r.id);
        }
        ASSERT_EQ(seen.size(), all.rays.size()) << "n = " << n;
        std::size_t k = 0;
        for (std::uint32_t id : seen) EXPECT_EQ(id, all.rays[k++].id);  // each exactly once
    }
}

TEST(Bounces, NextBounceKeepsPixelAndSurfaceOfReflectiveHitsOnly) {
    const Scene scene = make_default_scene();
    const FlatScene flat = testing::flat_of(scene);
    Camera camera = scene.camera;
    camera.width = 160;
    camera.height = 90;
    RayBatch primary;
    primary.rays = camera_rays(camera);
    for (const Ray& r : primary.rays) primary.surface_points.push_back(r.origin + r.direction);
    std::vector<Hit> hits(primary.rays.size());
    trace_oracle(flat, primary.rays, hits);
    RayBatch next;
    next_bounce_rays(flat, primary, hits, next);
    std::size_t reflective = 0;
    for (std::size_t i = 0; i < hits.size(); ++i) {
        if (hits[i].is_hit() && flat.materials[flat.material(hits[i].prim)].reflectivity > 0) {
            const Ray& r = next.rays[reflective];
            EXPECT_EQ(r.id, primary.rays[i].id);
            EXPECT_EQ(next.surface_points[reflective].x, primary.surface_points[i].x);
            const Ray expected = reflected_ray(flat, primary.rays[i], hits[i]);
            EXPECT_EQ(r.direction.x, expected.direction.x);
            EXPECT_EQ(r.origin.y, expected.origin.y);
            ++reflective;
        }
    }
    EXPECT_GT(reflective, 100u);
    EXPECT_EQ(next.rays.size(), reflective);
}

TEST(DrawRayPacking, GroupsHitsByMaterialInRayOrderAndSkipsMisses) {
    const Scene scene = make_default_scene();
    const FlatScene flat = testing::flat_of(scene);
    RayBatch batch;
    batch.rays = testing::random_rays(3 * kPackChunk + 5, 11, 3.5f);  // several chunks
    for (std::size_t i = 0; i < batch.rays.size(); ++i) {
        batch.surface_points.push_back({static_cast<float>(i), 0, 0});  // tags the ray
    }
    std::vector<Hit> hits(batch.rays.size());
    trace_oracle(flat, batch.rays, hits);
    DrawRayBatch out;
    pack_draw_rays(flat, batch, hits, out);
    for (int threads : {1, 3}) {  // the chunks' schedule changes nothing
        DrawRayBatch again;
        tbb::task_arena(threads).execute([&] { pack_draw_rays(flat, batch, hits, again); });
        ASSERT_EQ(again.records.size(), out.records.size());
        EXPECT_EQ(std::memcmp(again.records.data(), out.records.data(),
                              out.records.size() * sizeof(DrawRay)), 0) << threads << " threads";
        ASSERT_EQ(again.ranges.size(), out.ranges.size());
    }

    std::size_t hit_count = 0;
    for (const Hit& h : hits) hit_count += h.is_hit() ? 1 : 0;
    ASSERT_EQ(out.records.size(), hit_count);
    ASSERT_GT(out.ranges.size(), 3u);
    std::uint32_t next_first = 0;
    for (std::size_t r = 0; r < out.ranges.size(); ++r) {
        const MaterialRange& range = out.ranges[r];
        EXPECT_EQ(range.first, next_first);  // contiguous, no gaps
        EXPECT_GT(range.count, 0u);
        if (r > 0) {
            EXPECT_GT(range.material, out.ranges[r - 1].material);
        }
        next_first += range.count;
        float last_tag = -1;
        for (std::uint32_t k = range.first; k < range.first + range.count; ++k) {
            const DrawRay& d = out.records[k];
            const auto i = static_cast<std::size_t>(d.origin.x);
            ASSERT_TRUE(hits[i].is_hit());
            const FullTriangle tri = flat.full(hits[i].prim);
            EXPECT_EQ(tri.material, range.material);
            EXPECT_GT(d.origin.x, last_tag);  // ray order within a material
            last_tag = d.origin.x;
            const Vec3 p = hit_position(tri, hits[i]);
            EXPECT_EQ(d.hit.x, p.x);
            EXPECT_EQ(d.hit.z, p.z);
            // The normal faces the ray; the texcoord is the interpolated one, in halves.
            EXPECT_LE(dot(unpack_snorm10x3(d.normal), batch.rays[i].direction), 1e-3f);
            const float w = 1 - hits[i].u - hits[i].v;
            const float u = tri.uv0.x * w + tri.uv1.x * hits[i].u + tri.uv2.x * hits[i].v;
            EXPECT_NEAR(half_to_float(static_cast<std::uint16_t>(d.texcoord & 0xFFFF)), u, 1e-3f);
        }
    }
    EXPECT_EQ(next_first, out.records.size());
}

}  // namespace
}  // namespace glint
