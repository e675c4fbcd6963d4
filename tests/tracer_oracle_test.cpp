// The divide-and-conquer reference against brute force: same prim, bit-identical t, u, v,
// on random soups of every kind and with different recursion thresholds.

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>
#include <span>
#include <string>
#include <tuple>

#include "glint/dacrt.h"
#include "glint/oracle.h"
#include "test_support.h"

namespace glint {
namespace {

using testing::SoupKind;

class SoupAgainstOracle
    : public ::testing::TestWithParam<std::tuple<SoupKind, std::size_t, std::uint64_t>> {};

TEST_P(SoupAgainstOracle, DacrtMatchesOracleExactly) {
    const auto [kind, triangles, seed] = GetParam();
    const FlatScene flat = testing::make_soup(kind, triangles, seed);
    const std::vector<Ray> rays = testing::mixed_rays(flat, 3000, seed * 7 + 1);
    std::vector<Hit> expected(rays.size()), actual(rays.size());
    trace_oracle(flat, rays, expected);

    std::size_t hits = 0, hittable = 0;
    for (const Hit& h : expected) hits += h.is_hit() ? 1 : 0;
    for (const IntersectTriangle& t : flat.intersect) {
        const Vec3 ng = t.normal();
        hittable += (ng.x != 0 || ng.y != 0 || ng.z != 0);
    }
    if (hittable > 0) {
        EXPECT_GT(hits, rays.size() / 10) << "the case should exercise hits, not only misses";
    }

    for (const DacrtOptions& options : {DacrtOptions{}, DacrtOptions{1, 1}, DacrtOptions{64, 2}}) {
        trace_dacrt_reference(flat, rays, actual, options);
        EXPECT_TRUE(testing::hits_identical(expected, actual))
            << "leaf rays " << options.leaf_max_rays << ", leaf triangles "
            << options.leaf_max_triangles;
    }
}

INSTANTIATE_TEST_SUITE_P(
    Soups, SoupAgainstOracle,
    ::testing::Combine(::testing::Values(SoupKind::uniform, SoupKind::clustered,
                                         SoupKind::thin_slab, SoupKind::huge_and_tiny,
                                         SoupKind::duplicated, SoupKind::zero_area),
                       ::testing::Values(std::size_t{1}, std::size_t{9}, std::size_t{700}),
                       ::testing::Values(std::uint64_t{1}, std::uint64_t{2})),
    [](const auto& p) {
        return testing::to_string(std::get<0>(p.param)) + "_" +
               std::to_string(std::get<1>(p.param)) + "_seed" +
               std::to_string(std::get<2>(p.param));
    });

TEST(DacrtDegenerate, AllCentroidsEqualAndHugeTriangles) {
    // Every triangle shares one centroid and spans the whole scene: the split cannot
    // separate anything, every ray goes both ways, and the answer must still be exact.
    std::vector<std::array<Vec3, 3>> tris;
    for (int i = 0; i < 300; ++i) {
        const float a = 0.01f * float(i);
        tris.push_back({Vec3{-10, -10 + a, -10}, Vec3{10, -10, 10 - a}, Vec3{0, 20 - a, 0}});
    }
    const FlatScene flat = testing::make_flat(tris);
    const auto rays = testing::random_rays(2000, 99);
    std::vector<Hit> expected(rays.size()), actual(rays.size());
    trace_oracle(flat, rays, expected);
    const DacrtStats stats = trace_dacrt_reference(flat, rays, actual);
    EXPECT_TRUE(testing::hits_identical(expected, actual));
    EXPECT_LE(stats.max_depth, 10u) << "the depth is bounded by log2(triangles)";
}

TEST(DacrtDegenerate, NoRaysAndOneTriangle) {
    const FlatScene flat = testing::make_soup(SoupKind::uniform, 1, 3);
    std::vector<Hit> none;
    EXPECT_NO_THROW(trace_dacrt_reference(flat, {}, none));
    EXPECT_THROW(trace_dacrt_reference(flat, testing::random_rays(2, 1), none),
                 std::invalid_argument);
}

// Soups moved far from the rays' origins, with small triangles: Moeller-Trumbore's t is then
// least exact, and a candidate whose point lies off its triangle must not cull the real
// closest hit (moller_trumbore.h, ray_box.h). Each case here gave the parallel tracer other
// hits than the oracle's before hits had to name a point near their triangle.
TEST(DacrtFarFromTheOrigin, BothTracersMatchTheOracle) {
    struct Case {
        SoupKind kind;
        float scale, offset;
        std::uint64_t seed;
    };
    for (const Case& c : {Case{SoupKind::huge_and_tiny, 0.1f, -3000, 1},
                          Case{SoupKind::huge_and_tiny, 1, 1e4f, 2},
                          Case{SoupKind::clustered, 0.01f, -3000, 3},
                          Case{SoupKind::clustered, 1, 1e5f, 2}}) {
        const FlatScene soup = testing::make_soup(c.kind, 500, c.seed);
        std::vector<std::array<Vec3, 3>> tris;
        const auto moved = [&](Vec3 p) {
            return Vec3{p.x * c.scale + c.offset, p.y * c.scale - c.offset * 0.5f,
                        p.z * c.scale + c.offset * 0.25f};
        };
        for (const IntersectTriangle& t : soup.intersect) {
            tris.push_back({moved(t.v0), moved(t.v0 + t.e1), moved(t.v0 + t.e2)});
        }
        const FlatScene flat = testing::make_flat(tris);
        const std::vector<Ray> rays =
            testing::mixed_rays(flat, 2000, c.seed * 3 + static_cast<std::uint64_t>(c.kind));
        testing::expect_tracers_match_oracle(flat, rays, rays.size() / 4,
                                             testing::to_string(c.kind) + " x" +
                                                 std::to_string(c.scale) + " at " +
                                                 std::to_string(c.offset));
    }
}

// Small triangles beside a few whose coordinates reach 1e20 to 1e30: the compact records'
// grid (triangle_grid.h) then spans the large ones, a step of it is far larger than the
// small ones, which all fall in one cell and share its box, and the splits cannot separate
// them by their centroids. The answers must stay exact. (A throwaway fuzz of such scenes,
// 120 of them at 1e3 to 1e38, every split, 1-3 threads and two ISAs, found no difference.)
TEST(DacrtMixedScales, BothTracersMatchTheOracle) {
    const FlatScene soup = testing::make_soup(SoupKind::uniform, 500, 4);
    std::vector<std::array<Vec3, 3>> small;
    for (const IntersectTriangle& t : soup.intersect) {
        small.push_back({t.v0, t.v0 + t.e1, t.v0 + t.e2});
    }
    struct Case {
        const char* what;
        std::vector<std::array<Vec3, 3>> large;
    };
    const Case cases[] = {
        {"a thin triangle 1e30 away",
         {{Vec3{1e30f, 1e30f, 1e30f}, Vec3{1.00001e30f, 1e30f, 1e30f},
           Vec3{1e30f, -1e30f, 1e30f}}}},
        {"a triangle of 1e30 through the small ones",
         {{Vec3{-1e30f, -1e30f, 0.5f}, Vec3{1e30f, -1e30f, 0.5f}, Vec3{0, 1e30f, 0.5f}}}},
        {"a floor of 1e20 below them and a wall beside",
         {{Vec3{-1e20f, -2, -1e20f}, Vec3{1e20f, -2, -1e20f}, Vec3{0, -2, 1e20f}},
          {Vec3{3, -1e20f, -1e20f}, Vec3{3, 1e20f, -1e20f}, Vec3{3, 0, 1e20f}}}},
    };
    for (const Case& c : cases) {
        std::vector<std::array<Vec3, 3>> tris = small;
        tris.insert(tris.end(), c.large.begin(), c.large.end());
        const FlatScene flat = testing::make_flat(tris);
        const std::vector<Ray> rays = testing::mixed_rays(flat, 2000, 23);
        testing::expect_tracers_match_oracle(flat, rays, rays.size() / 4, c.what);
    }
}

// Directions far shorter than unit length: t grows as |d| shrinks, and the filters' slab test,
// which replaces the components it cannot invert (ray_box.h, kTinyDirection), must still
// keep every ray whose hit lies in a box. Down to the least traceable direction (2^-100 of
// unit length; ray.h) both tracers give the oracle's hits. (With 1e-20 as the replacement
// both tracers missed hits of the rays shortened by 2^-70 and more.)
TEST(DacrtShortDirections, BothTracersMatchTheOracle) {
    for (const SoupKind kind : {SoupKind::uniform, SoupKind::huge_and_tiny}) {
        const FlatScene flat = testing::make_soup(kind, 500, 6);
        const std::vector<Ray> unit = testing::mixed_rays(flat, 2000, 17);
        for (const int shorter_by : {30, 70, 90, 99}) {
            std::vector<Ray> rays = unit;
            for (Ray& r : rays) {
                r.direction = {std::ldexp(r.direction.x, -shorter_by),
                               std::ldexp(r.direction.y, -shorter_by),
                               std::ldexp(r.direction.z, -shorter_by)};
            }
            testing::expect_tracers_match_oracle(
                flat, rays, rays.size() / 4,
                testing::to_string(kind) + ", directions x 2^-" + std::to_string(shorter_by));
        }
    }
}

// Every step of the hit test is a product, quotient or difference of coordinates, so
// multiplying them by a power of two changes no bit of an answer as long as nothing
// overflows or falls to a subnormal. A scene and its rays scaled by 2^k (vertices, origins
// and directions: t stays) must give the same hits, and directions alone scaled by 2^j
// (tnear and tfar by 2^-j) the same triangles, u and v, with t times 2^-j. An absolute
// tolerance anywhere (the oracle's test, the tracers' last check of each winner, the
// filters' or the grid's slack) fails this; the scene at 2^-30 has edges of 1e-12.
TEST(DacrtPowerOfTwoScale, AnswersScaleExactly) {
    const auto scaled = [](Vec3 v, int k) {
        return Vec3{std::ldexp(v.x, k), std::ldexp(v.y, k), std::ldexp(v.z, k)};
    };
    for (const SoupKind kind : {SoupKind::uniform, SoupKind::thin_slab, SoupKind::huge_and_tiny}) {
        // The soup's corners, from which both scenes are built (v0 + e1 need not give back
        // the v1 that e1 came from).
        std::vector<std::array<Vec3, 3>> corners;
        for (const IntersectTriangle& t : testing::make_soup(kind, 600, 31).intersect) {
            corners.push_back({t.v0, t.v0 + t.e1, t.v0 + t.e2});
        }
        const FlatScene base = testing::make_flat(corners);
        const std::vector<Ray> base_rays = testing::mixed_rays(base, 2000, 32);
        std::vector<Hit> expected(base_rays.size());
        trace_oracle(base, base_rays, expected);

        for (const int k : {-30, 30}) {
            std::vector<std::array<Vec3, 3>> tris;
            for (const auto& [a, b, c] : corners) {
                tris.push_back({scaled(a, k), scaled(b, k), scaled(c, k)});
            }
            const FlatScene flat = testing::make_flat(tris);
            std::vector<Ray> rays = base_rays;
            for (Ray& r : rays) {
                r.origin = scaled(r.origin, k);
                r.direction = scaled(r.direction, k);
            }
            const std::string where = testing::to_string(kind) + ", scene x 2^" + std::to_string(k);
            std::vector<Hit> oracle(rays.size());
            trace_oracle(flat, rays, oracle);
            EXPECT_TRUE(testing::hits_identical(expected, oracle)) << where;
            testing::expect_tracers_match_oracle(flat, rays, rays.size() / 4, where);
        }

        for (const int j : {-20, 20}) {
            std::vector<Ray> rays = base_rays;
            for (Ray& r : rays) {
                r.direction = scaled(r.direction, j);
                r.tnear = std::ldexp(r.tnear, -j);
                r.tfar = std::ldexp(r.tfar, -j);
            }
            std::vector<Hit> hits_scaled = expected;
            for (Hit& h : hits_scaled) h.t = std::ldexp(h.t, -j);
            const std::string where =
                testing::to_string(kind) + ", directions x 2^" + std::to_string(j);
            std::vector<Hit> oracle(rays.size());
            trace_oracle(base, rays, oracle);
            EXPECT_TRUE(testing::hits_identical(hits_scaled, oracle)) << where;
            testing::expect_tracers_match_oracle(base, rays, rays.size() / 4, where);
        }
    }
}

// Boxes on a grid, as rooms and buildings are made, and rays on the grid's planes: origins on
// the boxes' faces, edges and corners, directions with components of exactly +0 or -0 (the
// filters' slab test divides by them) or along an axis, some rays lying in a face's plane.
// Some boxes are flat (two coincident faces). Both tracers, at every ISA, against the oracle.
TEST(DacrtBoxWorld, RaysOnTheGridPlanesMatchTheOracle) {
    struct Case {
        float scale, offset;  // grid point p lies at p * scale + offset on every axis
        std::uint64_t seed;
    };
    for (const Case& c : {Case{1e-3f, 0, 1}, Case{1, 0, 2}, Case{1e3f, 0, 3}, Case{1, 1e4f, 4}}) {
        std::mt19937_64 rng(c.seed);
        std::uniform_int_distribution<int> cell(-4, 4), size(1, 3), pick(0, 9);
        std::uniform_real_distribution<float> anywhere(-5.0f, 5.0f), unit(-1.0f, 1.0f);
        const auto grid_point = [&](Vec3 p) {
            return p * c.scale + Vec3{c.offset, c.offset, c.offset};
        };
        std::vector<std::array<Vec3, 3>> tris;
        for (int b = 0; b < 80; ++b) {
            const Vec3 lo{float(cell(rng)), float(cell(rng)), float(cell(rng))};
            const Vec3 hi{lo.x + float(size(rng)), lo.y + float(size(rng)),
                          pick(rng) == 0 ? lo.z : lo.z + float(size(rng))};
            Vec3 corner[8];
            for (int i = 0; i < 8; ++i) {
                corner[i] = grid_point({i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y,
                                        i & 4 ? hi.z : lo.z});
            }
            for (const auto& q : {std::array{0, 1, 3, 2}, std::array{4, 5, 7, 6},
                                  std::array{0, 1, 5, 4}, std::array{2, 3, 7, 6},
                                  std::array{0, 2, 6, 4}, std::array{1, 3, 7, 5}}) {
                tris.push_back({corner[q[0]], corner[q[1]], corner[q[2]]});
                tris.push_back({corner[q[0]], corner[q[2]], corner[q[3]]});
            }
        }
        const FlatScene flat = testing::make_flat(tris);

        // A coordinate on a grid plane, halfway between two, or anywhere.
        const auto coordinate = [&] {
            const int k = pick(rng);
            return k < 5 ? float(cell(rng)) : k < 8 ? float(cell(rng)) + 0.5f : anywhere(rng);
        };
        const auto component = [&] {
            const int k = pick(rng);
            return k < 3 ? 0.0f : k < 5 ? -0.0f : k == 5 ? 1.0f : k == 6 ? -1.0f : unit(rng);
        };
        std::vector<Ray> rays(3000);
        for (std::size_t i = 0; i < rays.size(); ++i) {
            Ray& r = rays[i];
            r.origin = grid_point({coordinate(), coordinate(), coordinate()});  // in order: braces
            r.direction = {component(), component(), component()};
            if (r.direction.x == 0 && r.direction.y == 0 && r.direction.z == 0) {
                r.direction.z = -1;
            }
            if (pick(rng) == 0) r.tfar = 2 * c.scale;
            r.id = static_cast<std::uint32_t>(i);
        }

        testing::expect_tracers_match_oracle(
            flat, rays, rays.size() / 3,
            "scale " + std::to_string(c.scale) + ", offset " + std::to_string(c.offset));
    }
}

TEST(DacrtStatsTest, RecursionTestsFewerPairsThanBruteForce) {
    const FlatScene flat = testing::make_soup(SoupKind::uniform, 4000, 5);
    const auto rays = testing::random_rays(4000, 6);
    std::vector<Hit> hits(rays.size());
    const DacrtStats stats = trace_dacrt_reference(flat, rays, hits);
    EXPECT_LT(stats.pair_tests, rays.size() * flat.size() / 10);
    EXPECT_GT(stats.leaves, 0u);
}

}  // namespace
}  // namespace glint
