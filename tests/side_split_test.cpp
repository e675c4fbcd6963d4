// The one-pass two-way split of the midpoint split and of large-triangle isolation
// (plane_split.h): the sides are placed as documented with the bounds of what they hold, and
// large nodes, which place chunks in parallel, give bit for bit the result of any other
// thread count.

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <bit>
#include <string>
#include <vector>

#include "dacrt_split.h"
#include "plane_split.h"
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
    // Sizes below, at and above one chunk, with a partial last chunk.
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
        for (int threads : {1, 2, 5}) {
            const std::string where =
                std::to_string(count) + " triangles, " + std::to_string(threads) + " threads";
            std::vector<Triangle> out(tris.size());
            SideSplit split{};
            tbb::task_arena(threads).execute([&] {
                split = split_by(tris, out.data(),
                                 [&](const Triangle& t) { return plane.goes_left(t); });
            });
            EXPECT_EQ(split.left_count, left.size()) << where;
            std::vector<std::uint32_t> ids;
            for (const Triangle& t : out) ids.push_back(t.id);
            EXPECT_EQ(ids, expected_ids) << where;
            expect_equal(split.left, bounds_of(left), where + ", left");
            expect_equal(split.right, bounds_of(right), where + ", right");
            if (threads == 1) {
                first = split;
            } else {
                EXPECT_TRUE(same_bits(split.left, first.left) &&
                            same_bits(split.right, first.right))
                    << where << ": bounds differ in their bits from 1 thread's";
            }
        }
    }
}

TEST(SideSplit, CountsTrianglesInParallelChunks) {
    const FlatScene flat =
        testing::make_soup(testing::SoupKind::huge_and_tiny, 2 * kParallelTriangleChunk + 5, 3);
    const NodeBounds bounds = bounds_of(flat.triangles);
    const LargeTest is_large(bounds);
    std::size_t expected = 0;
    for (const Triangle& t : flat.triangles) expected += is_large(t) ? 1 : 0;
    ASSERT_GT(expected, 0u);
    for (int threads : {1, 2, 5}) {
        std::size_t actual = 0;
        tbb::task_arena(threads).execute(
            [&] { actual = count_triangles(std::span<const Triangle>(flat.triangles), is_large); });
        EXPECT_EQ(actual, expected) << threads << " threads";
    }
}

TEST(SideSplit, LargestExtentTellsWhetherLargeTrianglesMayBePresent) {
    std::vector<std::array<Vec3, 3>> small;
    for (int i = 0; i < 50; ++i) {
        const float x = 0.1f * float(i);
        small.push_back({Vec3{x, 0, 0}, Vec3{x + 0.05f, 0, 0}, Vec3{x, 0.05f, 0.01f}});
    }
    const NodeBounds only_small = bounds_of(testing::make_flat(small).triangles);
    EXPECT_NEAR(only_small.largest.x, 0.05f, 1e-6f);
    EXPECT_NEAR(only_small.largest.z, 0.01f, 1e-6f);
    EXPECT_EQ(only_small.largest.y, 0.05f);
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
