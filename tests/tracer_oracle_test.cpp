// The divide-and-conquer reference against brute force: same prim, bit-identical t, u, v,
// on random soups of every kind and with different recursion thresholds.

#include <gtest/gtest.h>

#include <string>
#include <tuple>

#include "glint/dacrt.h"
#include "glint/isa.h"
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
        std::vector<Hit> expected(rays.size()), actual(rays.size());
        trace_oracle(flat, rays, expected);
        const std::string where = testing::to_string(c.kind) + " x" + std::to_string(c.scale) +
                                  " at " + std::to_string(c.offset);
        std::size_t hits = 0;
        for (const Hit& h : expected) hits += h.is_hit() ? 1 : 0;
        EXPECT_GT(hits, rays.size() / 4) << where;
        trace_dacrt_reference(flat, rays, actual);
        EXPECT_TRUE(testing::hits_identical(expected, actual)) << where << ", reference";
        for (Isa isa : {Isa::scalar, Isa::sse4, Isa::avx2, Isa::avx512}) {
            if (!isa_supported(isa)) continue;
            DacrtOptions options;
            options.isa = isa;
            trace_dacrt(flat, rays, actual, options);
            EXPECT_TRUE(testing::hits_identical(expected, actual))
                << where << ", " << to_string(isa);
        }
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
