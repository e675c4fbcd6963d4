// Every kernel set's per-ray passes at the ends of a trace (simd/ray_io_kernel.h; the sets:
// kernel_sets.h) against the scalar statements they replace, bit for bit:
//  - load_rays against store_ray and the key (tfar, miss), and its bounds on tnear against
//    those of the traceable rays, for every kind of untraceable ray, every tail length of
//    every width and a chunk that does not start at ray 0; the records before the chunk
//    stay as they were;
//  - finish_hits against intersect_moller_trumbore over every triangle (the oracle's
//    answer, from its key), misses included, and its report of a winner whose point is far
//    from its triangle.

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

#include "glint/moller_trumbore.h"
#include "kernel_sets.h"
#include "simd/kernels.h"
#include "test_support.h"

namespace glint {
namespace {

std::uint32_t bits(float f) { return std::bit_cast<std::uint32_t>(f); }

/// Rays with every way of being untraceable mixed in, and the tfar values that need care.
std::vector<Ray> with_edge_cases(std::vector<Ray> rays) {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    for (std::size_t i = 0; i < rays.size(); ++i) {
        Ray& r = rays[i];
        // clang-format off
        switch (i % 14) {
            case 1: r.origin.y = nan; break;
            case 2: r.direction.z = kInfinity; break;
            case 3: r.direction = {0, 0, 0}; break;
            case 4: r.tnear = 2.0f, r.tfar = 1.0f; break;
            case 5: r.tfar = nan; break;
            case 6: r.tnear = -0.0f, r.tfar = -0.0f; break;  // traceable; the key's t is +0
            case 7: r.tfar = 3.5f; break;
            case 8: r.direction = {-r.direction.x, -0.0f, r.direction.z}; break;
            case 9: r.tnear = -kInfinity; break;
            case 10: r.direction = {0x1p-101f, -0x1.fffffep-101f, 0}; break;  // vanishing
            case 11:  // short but traceable: the same segment, with t in units 2^99 shorter
                r.direction = {std::ldexp(r.direction.x, -99), std::ldexp(r.direction.y, -99),
                               std::ldexp(r.direction.z, -99)};
                r.tnear = std::ldexp(r.tnear, 99), r.tfar = std::ldexp(r.tfar, 99);
                break;
            default: break;
        }
        // clang-format on
    }
    return rays;
}

TEST(LoadRaysKernel, EveryIsaWritesTheRecordsAndKeysOfStoreRay) {
    const FlatScene flat = testing::make_soup(testing::SoupKind::uniform, 20, 4);
    const std::vector<testing::KernelSet> sets = testing::kernel_sets();
    for (const testing::KernelSet& set : sets) {
        const simd::LoadRaysKernel load_rays = set.kernels.load_rays;
        for (std::size_t begin : {std::size_t{0}, simd::kMaxLanes, 3 * simd::kMaxLanes}) {
            for (std::size_t count = 0; count <= 40; ++count) {
                const std::size_t end = begin + count;
                const std::vector<Ray> rays =
                    with_edge_cases(testing::mixed_rays(flat, end, 31 * count + begin));
                simd::RayStreamStorage storage;
                const simd::RayStream out = storage.view(end);
                for (int f = 0; f < simd::kRayFields; ++f) std::fill_n(out.fields[f], end, 7.0f);
                std::vector<std::atomic<std::uint64_t>> keys(end);
                for (auto& key : keys) key = 42;

                const Vec3 centre{0.25f, -0.5f, 0.0f};
                const simd::LoadedRays loaded =
                    load_rays(rays, begin, end, centre, out, keys.data());

                const std::string where = set.name + ", rays [" +
                                          std::to_string(begin) + ", " + std::to_string(end) + ")";
                simd::RayStreamStorage expected_storage;
                const simd::RayStream expected = expected_storage.view(end);
                simd::BelowCentre expected_below = {};
                float least_tnear = kInfinity, greatest_tnear = -kInfinity;
                for (std::size_t i = 0; i < end; ++i) {
                    if (i < begin) {
                        for (int f = 0; f < simd::kRayFields; ++f)
                            ASSERT_EQ(out.fields[f][i], 7.0f) << where;
                        ASSERT_EQ(keys[i], 42u) << where;
                        continue;
                    }
                    simd::store_ray(expected, i, rays[i], static_cast<std::uint32_t>(i));
                    for (int f = 0; f < simd::kRayFields; ++f) {
                        ASSERT_EQ(bits(out.fields[f][i]), bits(expected.fields[f][i]))
                            << where << ", ray " << i << ", field " << f;
                    }
                    const Ray& r = rays[i];
                    const float key_t = ray_is_traceable(r) ? r.tfar + 0.0f : kInfinity;
                    ASSERT_EQ(keys[i], hit_key(key_t, kMissPrim)) << where << ", ray " << i;
                    if (ray_is_traceable(r)) {
                        least_tnear = std::min(least_tnear, r.tnear);
                        greatest_tnear = std::max(greatest_tnear, r.tnear);
                    }
                    for (int axis = 0; axis < 3; ++axis) {
                        expected_below[axis] +=
                            expected.fields[simd::ox + axis][i] < centre[axis] ? 1 : 0;
                    }
                }
                EXPECT_EQ(loaded.below_centre, expected_below) << where;
                EXPECT_EQ(loaded.least_tnear, least_tnear) << where;
                EXPECT_EQ(loaded.greatest_tnear, greatest_tnear) << where;
            }
        }
    }
    EXPECT_GE(sets.size(), 2u);
}

TEST(FinishHitsKernel, EveryIsaReproducesTheScalarTestsHit) {
    // Records in a random order: a winner's data is found through records.
    const FlatScene flat =
        testing::with_records_shuffled(testing::make_soup(testing::SoupKind::uniform, 60, 9), 9);
    // Short runs for the tails, and long ones for the winners asked for ahead, which ends
    // 8 blocks (up to 128 rays) before a run's end.
    std::vector<std::size_t> counts(41);
    std::iota(counts.begin(), counts.end(), std::size_t{0});
    counts.insert(counts.end(), {150, 301});
    const std::vector<testing::KernelSet> sets = testing::kernel_sets();
    for (const testing::KernelSet& set : sets) {
        for (const bool prefetch_winners : {false, true}) {
            const simd::FinishHitsKernel finish_hits = set.kernels.finish_hits;
            std::size_t ray_count = 0, hit_count = 0;
            for (std::size_t begin : {std::size_t{0}, std::size_t{5}}) {
                for (const std::size_t count : counts) {
                    const std::size_t end = begin + count;
                    const std::vector<Ray> rays =
                        with_edge_cases(testing::aimed_rays(flat, end, 17 * count + begin));
                    std::vector<Hit> expected(end);
                    std::vector<std::atomic<std::uint64_t>> keys(end);
                    ray_count += count;
                    for (std::size_t i = 0; i < end; ++i) {
                        const Ray& r = rays[i];
                        Hit best{kMissPrim, r.tfar};
                        if (ray_is_traceable(r)) {
                            for (std::uint32_t id = 0; id < flat.intersect.size(); ++id) {
                                intersect_moller_trumbore(r.origin, r.direction, r.tnear,
                                                          flat.intersect[flat.records[id]], id,
                                                          best);
                            }
                        }
                        expected[i] = best.is_hit() ? best : Hit{};
                        keys[i] = best.is_hit() ? hit_key(best.t, best.prim)
                                                : hit_key(kInfinity, kMissPrim);
                        hit_count += i >= begin && best.is_hit() ? 1 : 0;
                    }
                    std::vector<Hit> hits(end, Hit{7, 7.0f, 7.0f, 7.0f});

                    std::vector<std::uint32_t> redo(end - begin);
                    EXPECT_EQ(finish_hits(rays, begin, end, keys.data(), flat.intersect.data(),
                                          flat.records.data(), hits.data(), redo.data(),
                                          prefetch_winners),
                              0u)
                        << "every winner is a hit of the whole test";

                    const std::string where =
                        set.name + (prefetch_winners ? ", asking ahead" : "") + ", rays [" +
                        std::to_string(begin) + ", " + std::to_string(end) + ")";
                    for (std::size_t i = 0; i < end; ++i) {
                        const Hit want = i < begin ? Hit{7, 7.0f, 7.0f, 7.0f} : expected[i];
                        ASSERT_EQ(hits[i].prim, want.prim) << where << ", ray " << i;
                        ASSERT_EQ(bits(hits[i].t), bits(want.t)) << where << ", ray " << i;
                        ASSERT_EQ(bits(hits[i].u), bits(want.u)) << where << ", ray " << i;
                        ASSERT_EQ(bits(hits[i].v), bits(want.v)) << where << ", ray " << i;
                    }
                }
            }
            // Half the edge cases cannot hit; a quarter of all rays hitting leaves enough to test.
            EXPECT_GT(hit_count, ray_count / 4) << set.name << ": too few rays hit to test";
        }
    }
    EXPECT_GE(sets.size(), 2u);
}

TEST(FinishHitsKernel, EveryIsaFlagsAWinnerWhosePointIsFarFromItsTriangle) {
    // The tiny triangle far from the origin of intersect_test.cpp: the leaves' arithmetic
    // passes it, with a point about 1.7 away, so the trace must test that ray again.
    const FlatScene flat = testing::make_flat(
        {{Vec3{0x1.86a0cap+16f, -0x1.869eap+15f, 0x1.86a212p+14f},
          Vec3{0x1.86a0ccp+16f, -0x1.869eap+15f, 0x1.86a214p+14f},
          Vec3{0x1.86a0ccp+16f, -0x1.869ea2p+15f, 0x1.86a214p+14f}}});
    Ray far;
    far.origin = {-0x1.61c85p-1f, 0x1.1c3068p+0f, 0x1.21edp-6f};
    far.direction = {0x1.869fc8p+16f, -0x1.86a026p+15f, 0x1.86a04ep+14f};
    Hit candidate;
    ASSERT_TRUE(moller_trumbore_candidate(far.origin, far.direction, 0, flat.intersect[0], 0,
                                          candidate));
    // Ray 0 hits an ordinary way (its key is the test's answer), ray 1 names the far point.
    const Ray near = testing::aimed_rays(flat, 1, 5)[0];
    Hit near_hit{kMissPrim, near.tfar};
    intersect_moller_trumbore(near.origin, near.direction, near.tnear, flat.intersect[0], 0,
                              near_hit);
    const std::vector<Ray> rays = {near, far, near};
    const std::vector<testing::KernelSet> sets = testing::kernel_sets();
    for (const testing::KernelSet& set : sets) {
        std::vector<std::atomic<std::uint64_t>> keys(rays.size());
        for (std::size_t i = 0; i < rays.size(); ++i) {
            const bool hit = i == 1 || near_hit.is_hit();
            keys[i] = hit ? hit_key(i == 1 ? candidate.t : near_hit.t, 0)
                          : hit_key(kInfinity, kMissPrim);
        }
        std::vector<Hit> hits(rays.size());
        std::vector<std::uint32_t> redo(rays.size());
        ASSERT_EQ(set.kernels.finish_hits(rays, 0, rays.size(), keys.data(),
                                          flat.intersect.data(), flat.records.data(),
                                          hits.data(), redo.data(), false),
                  1u)
            << set.name;
        EXPECT_EQ(redo[0], 1u) << set.name;
    }
    EXPECT_GE(sets.size(), 2u);
}

}  // namespace
}  // namespace glint
