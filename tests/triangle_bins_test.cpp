// The binning of the binned split, which large nodes do in parallel chunks: the chunks
// merged give exactly the bins of one pass, and a tracer whose root and first levels take
// that path still gives the oracle's answers for any thread count.

#include "triangle_bins.h"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <bit>

#include "dacrt_split.h"
#include "glint/dacrt.h"
#include "glint/oracle.h"
#include "test_support.h"

namespace glint {
namespace {

void expect_same_bits(const Aabb& a, const Aabb& b, const std::string& where) {
    for (int axis = 0; axis < 3; ++axis) {
        EXPECT_EQ(std::bit_cast<std::uint32_t>(a.lo[axis]),
                  std::bit_cast<std::uint32_t>(b.lo[axis]))
            << where;
        EXPECT_EQ(std::bit_cast<std::uint32_t>(a.hi[axis]),
                  std::bit_cast<std::uint32_t>(b.hi[axis]))
            << where;
    }
}

TEST(TriangleBins, ParallelChunksGiveTheBinsOfOnePass) {
    // Sizes below, at and above one chunk, with a partial last chunk.
    for (std::size_t count :
         {std::size_t{100}, kParallelTriangleChunk, 3 * kParallelTriangleChunk + 777}) {
        const FlatScene flat = testing::make_soup(testing::SoupKind::huge_and_tiny, count, count);
        const std::span<const Triangle> tris = flat.triangles;

        std::vector<Triangle> copy;
        const NodeBounds bounds = copy_with_bounds(tris, copy);
        ASSERT_EQ(copy.size(), tris.size());
        EXPECT_TRUE(std::equal(copy.begin(), copy.end(), tris.begin(),
                               [](const Triangle& a, const Triangle& b) { return a.id == b.id; }));
        const NodeBounds one_pass = bounds_of(tris);
        expect_same_bits(bounds.box, one_pass.box, "box");
        expect_same_bits(bounds.centroids, one_pass.centroids, "centroids");

        BinAccumulator serial(bounds);
        for (const Triangle& t : tris) serial.add(t);
        const NodeBins expected = serial.finish();
        for (int threads : {1, 2, 5}) {
            NodeBins actual;
            tbb::task_arena(threads).execute([&] { actual = bin_triangles(tris, bounds).total; });
            const std::string where =
                std::to_string(count) + " triangles, " + std::to_string(threads) + " threads";
            EXPECT_EQ(actual.large, expected.large) << where;
            std::size_t total = 0;
            for (int b = 0; b < kSplitBins; ++b) {
                EXPECT_EQ(actual.count[b], expected.count[b]) << where << ", bin " << b;
                expect_same_bits(actual.bounds[b].box, expected.bounds[b].box, where);
                expect_same_bits(actual.bounds[b].centroids, expected.bounds[b].centroids, where);
                total += actual.count[b];
            }
            EXPECT_EQ(total, count) << where;
        }
    }
}

TEST(TriangleBins, LargeSceneMatchesTheOracleForAnyThreadCount) {
    // Enough triangles that the root and the first levels split in parallel chunks.
    const FlatScene flat =
        testing::make_soup(testing::SoupKind::clustered, 5 * kParallelTriangleChunk, 9);
    const auto rays = testing::mixed_rays(flat, 400, 10);
    std::vector<Hit> expected(rays.size());
    trace_oracle(flat, rays, expected);
    for (DacrtSplit split : {DacrtSplit::midpoint, DacrtSplit::binned_sah}) {
        DacrtOptions options;
        options.split = split;
        for (int threads : {1, 2, 3}) {
            std::vector<Hit> actual(rays.size());
            tbb::task_arena(threads).execute([&] { trace_dacrt(flat, rays, actual, options); });
            EXPECT_TRUE(testing::hits_identical(expected, actual))
                << threads << " threads, split " << static_cast<int>(split);
        }
    }
}

}  // namespace
}  // namespace glint
