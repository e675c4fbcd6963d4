// The grid of the recursion's 16-bit triangle boxes (triangle_grid.h): every world box it
// gives back holds its triangle, for scenes near the origin or far from it, tiny or huge,
// flat or a single point; and the tracers stay exact on such scenes.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "glint/dacrt.h"
#include "glint/oracle.h"
#include "glint/triangle_grid.h"
#include "test_support.h"

namespace glint {
namespace {

using Triangles = std::vector<std::array<Vec3, 3>>;

// Triangles of every size, from a tenth of the scene down to a millionth, around `centre`.
Triangles random_triangles(std::size_t count, Vec3 centre, float scale, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<float> unit(-1.0f, 1.0f), exponent(-6.0f, -1.0f);
    Triangles tris;
    for (std::size_t i = 0; i < count; ++i) {
        const Vec3 c = centre + Vec3{unit(rng), unit(rng), unit(rng)} * scale;
        const float size = scale * std::pow(10.0f, exponent(rng));
        std::array<Vec3, 3> t;
        for (Vec3& v : t) v = c + Vec3{unit(rng), unit(rng), unit(rng)} * size;
        tris.push_back(t);
    }
    return tris;
}

bool holds(const Aabb& outer, const Aabb& inner) {
    return outer.lo.x <= inner.lo.x && outer.lo.y <= inner.lo.y && outer.lo.z <= inner.lo.z &&
           outer.hi.x >= inner.hi.x && outer.hi.y >= inner.hi.y && outer.hi.z >= inner.hi.z;
}

// Every triangle's world box holds it, and where it is finite is no looser than two steps
// and the slack on each side (so that the grid is not trivially the whole scene).
void expect_boxes_hold(const Triangles& tris, const std::string& where) {
    const FlatScene flat = testing::make_flat(tris);
    const TriangleGrid& grid = flat.grid;
    ASSERT_TRUE(std::isfinite(grid.step) && grid.step > 0 && std::isfinite(grid.inv_step))
        << where;
    const float loose = 2 * grid.step + 2 * grid.slack;
    std::size_t failures = 0;
    for (std::size_t i = 0; i < tris.size() && failures < 5; ++i) {
        Aabb exact;
        for (const Vec3& v : tris[i]) exact.extend(v);
        const Aabb world = grid.world_box(flat.triangles[i].grid_box());
        const Vec3 extra_lo = exact.lo - world.lo, extra_hi = world.hi - exact.hi;
        const bool tight = !is_finite(world.lo) || !is_finite(world.hi) ||
                           (extra_lo.x <= loose && extra_lo.y <= loose && extra_lo.z <= loose &&
                            extra_hi.x <= loose && extra_hi.y <= loose && extra_hi.z <= loose);
        const bool ok = holds(world, exact) && tight;
        if (!ok) ++failures;
        EXPECT_TRUE(ok) << where << ": triangle " << i << " x [" << exact.lo.x << ", "
                        << exact.hi.x << "] in [" << world.lo.x << ", " << world.hi.x << "]";
    }
}

TEST(TriangleGrid, WorldBoxesHoldTheirTrianglesAnywhere) {
    const struct {
        Vec3 centre;
        float scale;
    } cases[] = {{{0, 0, 0}, 1},       {{0, 0, 0}, 1e-4f},        {{0, 0, 0}, 1e5f},
                 {{1e4f, -3e3f, 7}, 1}, {{-3e6f, 2e6f, 5e5f}, 10}, {{1e5f, 0, 0}, 1e-2f}};
    std::uint64_t seed = 1;
    for (const auto& c : cases) {
        expect_boxes_hold(random_triangles(2000, c.centre, c.scale, seed++),
                          "centre " + std::to_string(c.centre.x) + ", scale " +
                              std::to_string(c.scale));
    }
}

TEST(TriangleGrid, FlatPointAndHugeScenesStillHoldTheirTriangles) {
    // A flat scene (zero extent on y), a single point, and one spanning nearly all floats.
    Triangles flat_tris = random_triangles(200, {0, 0, 0}, 1, 9);
    for (auto& t : flat_tris) {
        for (Vec3& v : t) v.y = 2.5f;
    }
    expect_boxes_hold(flat_tris, "flat");
    expect_boxes_hold({{Vec3{3, -1, 2}, Vec3{3, -1, 2}, Vec3{3, -1, 2}}}, "one point");
    expect_boxes_hold({{Vec3{-3e38f, -3e38f, 0}, Vec3{3e38f, 0, 1}, Vec3{0, 3e38f, -3e38f}},
                       {Vec3{1, 1, 1}, Vec3{1, 2, 1}, Vec3{2, 1, 1}}},
                      "huge");
    const TriangleGrid empty = TriangleGrid::covering(Aabb{});
    EXPECT_TRUE(empty.step > 0 && std::isfinite(empty.inv_step));
}

// The SSE quantisation against its statement, axis by axis in scalar code: the low side
// rounded down and the high side up, in steps from the origin, clamped to [0, kSteps].
TEST(TriangleGrid, StepsAreTheBoxRoundedOutwards) {
    const Aabb scene{{-2, -1, 0.5f}, {3, 1, 0.75f}};
    const TriangleGrid grid = TriangleGrid::covering(scene);
    // Inside the scene, and some corners outside it, where the steps clamp.
    Triangles tris = random_triangles(2000, {0.5f, 0, 0.6f}, 2.0f, 17);
    tris.push_back({Vec3{-2, -1, 0.5f}, Vec3{3, 1, 0.75f}, Vec3{-2, 1, 0.5f}});  // the corners
    const auto steps_of = [&](float world, int axis, bool up) {
        const float offset = (world - grid.origin[axis]) * grid.inv_step;
        const float clamped = std::min(std::max(offset, 0.0f), TriangleGrid::kSteps);
        const float rounded = up ? std::ceil(clamped) : std::floor(clamped);
        return static_cast<std::uint16_t>(rounded);
    };
    std::uint32_t id = 0;
    for (const auto& t : tris) {
        const Triangle q = grid.triangle(t[0], t[1], t[2], id);
        ASSERT_EQ(q.id, id);
        for (int axis = 0; axis < 3; ++axis) {
            const float lo = std::min({t[0][axis], t[1][axis], t[2][axis]});
            const float hi = std::max({t[0][axis], t[1][axis], t[2][axis]});
            const auto a = static_cast<std::size_t>(axis);
            ASSERT_EQ(q.lo[a], steps_of(lo, axis, false)) << "triangle " << id << ", axis " << axis;
            ASSERT_EQ(q.hi[a], steps_of(hi, axis, true)) << "triangle " << id << ", axis " << axis;
        }
        ++id;
    }
}

TEST(TriangleGrid, ANonFiniteCornerTakesTheWholeAxis) {
    const TriangleGrid grid = TriangleGrid::covering({{0, 0, 0}, {1, 1, 1}});
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const Triangle t = grid.triangle({0.5f, nan, 0.5f}, {0.5f, 0.5f, 0.5f}, {0.6f, 0.5f, 0.6f}, 7);
    EXPECT_EQ(t.id, 7u);
    EXPECT_EQ(t.lo[1], 0);
    EXPECT_EQ(t.hi[1], static_cast<std::uint16_t>(TriangleGrid::kSteps));
    EXPECT_GT(t.lo[0], 0);
    EXPECT_LT(t.hi[2], static_cast<std::uint16_t>(TriangleGrid::kSteps));
}

// Triangles and rays moved far from the origin and scaled: both tracers still equal the
// oracle bit for bit (the grid's rounding must stay inside what the filters keep).
TEST(TriangleGrid, TracersMatchTheOracleFarFromTheOrigin) {
    const FlatScene base = testing::make_soup(testing::SoupKind::clustered, 3000, 5);
    const std::vector<Ray> base_rays = testing::mixed_rays(base, 3000, 6);
    for (const auto& [offset, scale] : {std::pair{Vec3{2e4f, -5e3f, 1e3f}, 1.0f},
                                        std::pair{Vec3{3e5f, 0, -3e5f}, 100.0f},
                                        std::pair{Vec3{0.25f, 0, 0}, 1e-3f}}) {
        const auto [flat, rays] = testing::moved_case(base, base_rays, offset, scale);
        std::vector<Hit> expected(rays.size()), dacrt(rays.size()), reference(rays.size());
        trace_oracle(flat, rays, expected);
        std::size_t hits = 0;
        for (const Hit& h : expected) hits += h.is_hit() ? 1 : 0;
        EXPECT_GT(hits, rays.size() / 10) << "offset " << offset.x;
        trace_dacrt(flat, rays, dacrt);
        trace_dacrt_reference(flat, rays, reference);
        EXPECT_TRUE(testing::hits_identical(expected, dacrt)) << "dacrt, offset " << offset.x;
        EXPECT_TRUE(testing::hits_identical(expected, reference))
            << "reference, offset " << offset.x;
    }
}

}  // namespace
}  // namespace glint
