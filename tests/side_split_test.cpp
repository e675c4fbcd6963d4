// The two-way splits of plane_split.h, the midpoint split's and large-triangle isolation's:
// the sides are placed as documented with the bounds of what they hold, and large nodes,
// which work in parallel chunks, give bit for bit the result of any other thread count.

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <bit>
#include <cstring>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "dacrt_split.h"
#include "plane_split.h"
#include "simd/kernels.h"
#include "test_support.h"

namespace glint {
namespace {

void expect_equal(const Vec3& a, const Vec3& b, const std::string& where) {
    EXPECT_EQ(a.x, b.x) << where;
    EXPECT_EQ(a.y, b.y) << where;
    EXPECT_EQ(a.z, b.z) << where;
}

void expect_equal(const NodeBounds& a, const NodeBounds& b, const std::string& where) {
    expect_equal(a.box.lo, b.box.lo, where + ", box");
    expect_equal(a.box.hi, b.box.hi, where + ", box");
    expect_equal(a.centroids.lo, b.centroids.lo, where + ", centroids");
    expect_equal(a.centroids.hi, b.centroids.hi, where + ", centroids");
    expect_equal(a.largest, b.largest, where + ", largest");
}

bool same_bits(const NodeBounds& a, const NodeBounds& b) {
    const Vec3 va[] = {a.box.lo, a.box.hi, a.centroids.lo, a.centroids.hi, a.largest};
    const Vec3 vb[] = {b.box.lo, b.box.hi, b.centroids.lo, b.centroids.hi, b.largest};
    for (int k = 0; k < 5; ++k) {
        for (int axis = 0; axis < 3; ++axis) {
            if (std::bit_cast<std::uint32_t>(va[k][axis]) !=
                std::bit_cast<std::uint32_t>(vb[k][axis])) {
                return false;
            }
        }
    }
    return true;
}

TEST(SideSplit, PlacesBothSidesWithTheirBoundsForAnyThreadCount) {
    // Sizes below, at and above one chunk, with a partial last chunk; in chunks, for any
    // thread count, and in one pass.
    for (std::size_t count :
         {std::size_t{100}, kParallelTriangleChunk, 3 * kParallelTriangleChunk + 777}) {
        const FlatScene flat =
            testing::make_soup(testing::SoupKind::huge_and_tiny, count, count + 1);
        const std::span<const Triangle> tris = flat.triangles;
        const SplitPlane plane = SplitPlane::midpoint(bounds_of(tris).centroids);

        // What the documentation promises: left ones in their order, then the right ones in
        // reverse order, each side with its bounds.
        std::vector<Triangle> left, right;
        for (const Triangle& t : tris) {
            (t.centroid2(plane.axis()) < plane.position() ? left : right).push_back(t);
        }
        ASSERT_FALSE(left.empty());
        ASSERT_FALSE(right.empty());
        std::vector<std::uint32_t> expected_ids;
        for (const Triangle& t : left) expected_ids.push_back(t.id);
        for (auto it = right.rbegin(); it != right.rend(); ++it) expected_ids.push_back(it->id);

        SideSplit first{};
        for (const auto& [threads, in_parallel] :
             {std::pair{1, true}, {2, true}, {5, true}, {1, false}, {2, false}}) {
            const std::string where = std::to_string(count) + " triangles, " +
                                      std::to_string(threads) + " threads" +
                                      (in_parallel ? ", chunks in parallel" : ", one pass");
            std::vector<Triangle> out(tris.size());
            SideSplit split{};
            tbb::task_arena(threads).execute([&] {
                split = split_by_plane(tris, out.data(), plane, kBaselineTriangleKernels,
                                       in_parallel);
            });
            EXPECT_EQ(split.left_count, left.size()) << where;
            std::vector<std::uint32_t> ids;
            for (const Triangle& t : out) ids.push_back(t.id);
            EXPECT_EQ(ids, expected_ids) << where;
            expect_equal(split.left, bounds_of(left), where + ", left");
            expect_equal(split.right, bounds_of(right), where + ", right");
            if (threads == 1 && in_parallel) {
                first = split;
            } else {
                EXPECT_TRUE(same_bits(split.left, first.left) &&
                            same_bits(split.right, first.right))
                    << where << ": bounds differ in their bits from 1 thread's";
            }
        }
    }
}

std::vector<std::uint32_t> ids_of(std::span<const Triangle> tris) {
    std::vector<std::uint32_t> ids;
    for (const Triangle& t : tris) ids.push_back(t.id);
    return ids;
}

// An ISA's triangle kernels against the baseline's, bit for bit: the placed triangles (in
// chunks and in one pass), the count and both sides' bounds, for node sizes around the AVX2
// pair, the AVX-512 group of four and the chunk (from which AVX-512 places blocks of 16),
// triangles in runs of one side (sorted, the fast path) and mixed (shuffled), and planes
// that send everything to one side; large-triangle isolation; a run's bounds.
void expect_baselines_bits(const TriangleKernels& kernels) {
    for (const std::size_t count : {std::size_t{1}, std::size_t{2}, std::size_t{3},
                                    std::size_t{4}, std::size_t{5}, std::size_t{7},
                                    std::size_t{13}, std::size_t{64}, std::size_t{333},
                                    2 * kParallelTriangleChunk,
                                    2 * kParallelTriangleChunk + 6}) {
        const FlatScene flat =
            testing::make_soup(testing::SoupKind::huge_and_tiny, count, count + 5);
        const std::vector<Triangle>& shuffled = flat.triangles;
        std::vector<Triangle> sorted = flat.triangles;
        std::sort(sorted.begin(), sorted.end(), [](const Triangle& a, const Triangle& b) {
            return a.centroid2(0) < b.centroid2(0);
        });
        const NodeBounds bounds = bounds_of(flat.triangles);
        for (const std::vector<Triangle>* tris : {&shuffled, &std::as_const(sorted)}) {
            EXPECT_TRUE(same_bits(kernels.bounds(*tris), bounds_of(*tris))) << count;
            // Isolation's scan, for the node's own LargeTest, for ones that pick many, and at
            // exactly one triangle's extent (not large) and half a step below it (large).
            const LargeTest own(bounds);
            const float extent = (*tris)[0].hi_at(own.axis) - (*tris)[0].lo_at(own.axis);
            for (const float half :
                 {own.half, own.half / 4, own.half / 100, extent, extent - 0.5f}) {
                LargeTest is_large = own;
                is_large.half = half;
                std::vector<Triangle> expected = *tris, actual = *tris;
                const std::size_t max_right = std::max<std::size_t>(count / 4, 1);
                const auto a = split_off_large(std::span(expected), is_large, max_right,
                                               kBaselineTriangleKernels);
                const auto b = split_off_large(std::span(actual), is_large, max_right, kernels);
                ASSERT_EQ(a.has_value(), b.has_value()) << count << " triangles, half " << half;
                if (a) {
                    EXPECT_EQ(a->left_count, b->left_count);
                    EXPECT_TRUE(same_bits(a->left, b->left) && same_bits(a->right, b->right));
                }
                EXPECT_EQ(std::memcmp(expected.data(), actual.data(), count * sizeof(Triangle)), 0)
                    << count << " triangles, half " << half << ": isolated differently";
            }
            for (int axis = 0; axis < 3; ++axis) {
                const float mid = 0.5f * (bounds.centroids.lo[axis] + bounds.centroids.hi[axis]);
                for (const float position : {0.0f, mid, mid + 0.5f, 3 * TriangleGrid::kSteps}) {
                    const SplitPlane plane(axis, position);
                    const std::string where = std::to_string(count) + " triangles, axis " +
                                              std::to_string(axis) + ", position " +
                                              std::to_string(position);
                    std::vector<Triangle> expected(count);
                    const SideSplit a =
                        split_by_plane(*tris, expected.data(), plane, kBaselineTriangleKernels);
                    EXPECT_EQ(kernels.count_left(*tris, plane), a.left_count) << where;
                    // In chunks, and in one pass, whose stores may use the whole node.
                    for (const bool in_chunks : {true, false}) {
                        std::vector<Triangle> actual(count);
                        const SideSplit b =
                            split_by_plane(*tris, actual.data(), plane, kernels, in_chunks);
                        const std::string how = where + (in_chunks ? ", chunks" : ", one pass");
                        EXPECT_EQ(a.left_count, b.left_count) << how;
                        EXPECT_EQ(std::memcmp(expected.data(), actual.data(),
                                              count * sizeof(Triangle)),
                                  0)
                            << how << ": placed differently";
                        EXPECT_TRUE(same_bits(a.left, b.left) && same_bits(a.right, b.right))
                            << how << ": bounds differ";
                    }
                }
            }
        }
    }
}

TEST(SideSplit, Avx2KernelsGiveTheBaselinesBits) {
    if (!isa_supported(Isa::avx2)) GTEST_SKIP() << "this CPU has no AVX2";
    expect_baselines_bits(simd::triangle_kernels_avx2());
}

TEST(SideSplit, Avx512KernelsGiveTheBaselinesBits) {
    const TriangleKernels avx512 = simd::triangle_kernels_avx512();
    if (!isa_supported(Isa::avx512) || avx512.place == simd::triangle_kernels_avx2().place) {
        GTEST_SKIP() << "this CPU has no AVX-512 BW and BMI2";
    }
    expect_baselines_bits(avx512);
}

TEST(SideSplit, SplitsOffTheLargeTrianglesInPlaceForAnyThreadCount) {
    for (std::size_t count :
         {std::size_t{100}, kParallelTriangleChunk, 3 * kParallelTriangleChunk + 777}) {
        const FlatScene flat = testing::make_soup(testing::SoupKind::huge_and_tiny, count, count);
        const std::vector<Triangle>& tris = flat.triangles;
        const LargeTest is_large(bounds_of(tris));
        std::vector<Triangle> small, large;
        for (const Triangle& t : tris) (is_large(t) ? large : small).push_back(t);
        ASSERT_FALSE(large.empty());
        ASSERT_FALSE(small.empty());
        const std::size_t boundary = small.size();

        std::vector<Triangle> first;
        SideSplit first_split{};
        for (int threads : {1, 2, 5}) {
            const std::string where =
                std::to_string(count) + " triangles, " + std::to_string(threads) + " threads";
            std::vector<Triangle> moved = tris;
            std::optional<SideSplit> split;
            tbb::task_arena(threads).execute(
                [&] {
                    split = split_off_large(std::span(moved), is_large, large.size(),
                                            kBaselineTriangleKernels);
                });
            ASSERT_TRUE(split.has_value()) << where;
            EXPECT_EQ(split->left_count, boundary) << where;
            for (std::size_t i = 0; i < moved.size(); ++i) {
                EXPECT_EQ(is_large(moved[i]), i >= boundary) << where << ", slot " << i;
                // Only what had to move moved.
                if (is_large(tris[i]) == (i >= boundary)) {
                    EXPECT_EQ(moved[i].id, tris[i].id) << where << ", slot " << i;
                }
            }
            std::vector<std::uint32_t> all = ids_of(moved), expected = ids_of(tris);
            std::sort(all.begin(), all.end());
            std::sort(expected.begin(), expected.end());
            EXPECT_EQ(all, expected) << where << ": not a permutation";
            expect_equal(split->left, bounds_of(small), where + ", small side");
            expect_equal(split->right, bounds_of(large), where + ", large side");
            if (threads == 1) {
                first = moved;
                first_split = *split;
            } else {
                EXPECT_EQ(ids_of(moved), ids_of(first))
                    << where << ": the order differs from 1 thread's";
                EXPECT_TRUE(same_bits(split->left, first_split.left) &&
                            same_bits(split->right, first_split.right))
                    << where << ": bounds differ in their bits from 1 thread's";
            }
        }
    }
}

TEST(SideSplit, SplitsOffNothingWhenNoneOrTooManyQualify) {
    const FlatScene flat =
        testing::make_soup(testing::SoupKind::huge_and_tiny, 2 * kParallelTriangleChunk + 5, 3);
    const LargeTest is_large(bounds_of(flat.triangles));
    std::size_t large = 0;
    for (const Triangle& t : flat.triangles) large += is_large(t) ? 1 : 0;
    ASSERT_GT(large, 1u);
    for (int threads : {1, 2}) {
        std::vector<Triangle> tris = flat.triangles;
        tbb::task_arena(threads).execute([&] {
            EXPECT_FALSE(split_off_large(std::span(tris), is_large, large - 1,
                                         kBaselineTriangleKernels)
                             .has_value());
            LargeTest none = is_large;
            none.half = kInfinity;  // no extent is larger
            EXPECT_FALSE(split_off_large(std::span(tris), none, large, kBaselineTriangleKernels)
                             .has_value());
        });
        EXPECT_EQ(ids_of(tris), ids_of(flat.triangles)) << threads << " threads: triangles moved";
    }
}

TEST(SideSplit, LargestExtentTellsWhetherLargeTrianglesMayBePresent) {
    std::vector<std::array<Vec3, 3>> small;
    for (int i = 0; i < 50; ++i) {
        const float x = 0.1f * float(i);
        small.push_back({Vec3{x, 0, 0}, Vec3{x + 0.05f, 0, 0}, Vec3{x, 0.05f, 0.01f}});
    }
    const FlatScene flat = testing::make_flat(small);
    const NodeBounds only_small = bounds_of(flat.triangles);
    // In grid steps, each side rounded outwards: at most two steps more than the world's.
    const float step = flat.grid.step;
    EXPECT_NEAR(only_small.largest.x * step, 0.05f + step, step);
    EXPECT_NEAR(only_small.largest.y * step, 0.05f + step, step);
    EXPECT_NEAR(only_small.largest.z * step, 0.01f + step, step);
    EXPECT_FALSE(may_hold_large(only_small));

    std::vector<std::array<Vec3, 3>> with_huge = small;
    with_huge.push_back({Vec3{0, 1, 0}, Vec3{4.9f, 1, 0}, Vec3{0, 1.1f, 0}});
    EXPECT_TRUE(may_hold_large(bounds_of(testing::make_flat(with_huge).triangles)));

    NodeBounds unknown = only_small;
    unknown.largest = kLargestUnknown;
    EXPECT_TRUE(may_hold_large(unknown)) << "untracked extents must not rule out a count";
}

}  // namespace
}  // namespace glint
