// TriangleSplitter's root read where it is (kSource, and kPatched after the root's large
// triangles are split off by trades): every split down to the leaves must give what the
// splitter gives a copy of the root in array 0, bit for bit, in chunks and in one pass.

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "dacrt_split.h"
#include "simd/kernels.h"
#include "test_support.h"

namespace glint {
namespace {

bool same_bits(const NodeBounds& a, const NodeBounds& b) {
    const Vec3 va[] = {a.box.lo, a.box.hi, a.centroids.lo, a.centroids.hi, a.largest};
    const Vec3 vb[] = {b.box.lo, b.box.hi, b.centroids.lo, b.centroids.hi, b.largest};
    return std::memcmp(va, vb, sizeof va) == 0;
}

bool same_triangles(std::span<const Triangle> a, std::span<const Triangle> b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size_bytes()) == 0;
}

// Splits a node with both splitters and walks both trees together: the copy's node is in
// `copied_array`, the source's in `source_array`. Counts the nodes each kind of array held.
struct Walk {
    TriangleSplitter& copied;
    TriangleSplitter& source;
    bool in_chunks;
    std::array<std::size_t, 4> nodes_in{};  // by the source splitter's array of the node
    std::size_t mismatches = 0;

    void node(std::size_t begin, std::size_t end, int copied_array, int source_array,
              const NodeBounds& bounds, std::size_t depth) {
        ++nodes_in[static_cast<std::size_t>(source_array)];
        if (end - begin <= 8 || depth > 60) {
            if (!same_triangles(copied.leaf_range(copied_array, begin, end),
                                source.leaf_range(source_array, begin, end))) {
                ADD_FAILURE() << "leaf [" << begin << ", " << end << ") at depth " << depth;
                ++mismatches;
            }
            return;
        }
        const TriangleSplitter::Split a =
            copied.choose(begin, end, copied_array, bounds, depth, in_chunks);
        const TriangleSplitter::Split b =
            source.choose(begin, end, source_array, bounds, depth, in_chunks);
        if (a.mid != b.mid || a.axis != b.axis || !same_bits(a.left, b.left) ||
            !same_bits(a.right, b.right)) {
            ADD_FAILURE() << "split of [" << begin << ", " << end << ") at depth " << depth;
            ++mismatches;
            return;
        }
        if (a.mid == begin || a.mid == end) return;
        node(begin, a.mid, a.array, b.array, a.left, depth + 1);
        node(a.mid, end, a.array, b.array, a.right, depth + 1);
    }
};

// Small triangles in a unit cube, with, at random places in the array, a few that span the
// scene (the root's large ones), and with `cube_spans` a few that span the cube (large for
// the cube's node, which the root's small side then is, so that it is copied first).
std::vector<std::array<Vec3, 3>> cube_under_spans(std::size_t small, std::uint32_t seed,
                                                  bool cube_spans) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    std::vector<std::array<Vec3, 3>> tris;
    for (std::size_t i = 0; i < small; ++i) {
        const Vec3 a{unit(rng), unit(rng), unit(rng)};
        tris.push_back({a, a + Vec3{0.01f, 0.004f, 0}, a + Vec3{0, 0.006f, 0.01f}});
    }
    for (int i = 0; i < 6; ++i) {  // 40 wide, under the cube
        const float y = -1.0f - static_cast<float>(i);
        tris.push_back({Vec3{-20, y, -20}, Vec3{20, y, -20}, Vec3{20, y, 20}});
    }
    for (int i = 0; cube_spans && i < 4; ++i) {  // as wide as the cube, inside it
        const float z = 0.2f * static_cast<float>(i + 1);
        tris.push_back({Vec3{0, 0.5f, z}, Vec3{1, 0.5f, z}, Vec3{1, 0.6f, z}});
    }
    std::shuffle(tris.begin(), tris.end(), rng);
    return tris;
}

TEST(TriangleSplitter, RootReadWhereItIsSplitsAsACopyOfIt) {
    const simd::Kernels kernels = simd::kernels(resolve_isa(Isa::automatic));
    struct Case {
        std::string name;
        FlatScene flat;
    };
    std::vector<Case> cases;
    // The root's spans split off by trades, and the cube's triangles placed from there (in
    // three chunks), or, with spans of the cube among them, copied first.
    cases.push_back({"cube under spans", testing::make_flat(cube_under_spans(80000, 3, false))});
    cases.push_back(
        {"cube under spans of both", testing::make_flat(cube_under_spans(80000, 4, true))});
    cases.push_back({"huge and tiny", testing::make_soup(testing::SoupKind::huge_and_tiny,
                                                         3 * kParallelTriangleChunk + 77, 5)});
    cases.push_back({"uniform", testing::make_soup(testing::SoupKind::uniform, 5000, 7)});
    std::vector<DacrtOptions> options(4);
    options[1].isolate_large_triangles = false;
    options[2].split = DacrtSplit::binned_sah;  // copied first, then split as before
    options[3].balanced_below_depth = 2;        // halved by index from depth 2
    for (const Case& c : cases) {
        const std::span<const Triangle> root = c.flat.triangles;
        for (std::size_t o = 0; o < options.size(); ++o) {
            for (const bool in_chunks : {false, true}) {
                for (const int threads : {1, 3}) {
                    std::vector<Triangle> first, second(root.size()), own_first(root.size()),
                        own_second(root.size());
                    const NodeBounds bounds = copy_with_bounds(root, first, kernels.triangles);
                    TriangleSplitter copied(first, second, options[o], kernels.triangles);
                    TriangleSplitter source(own_first, own_second, options[o], kernels.triangles,
                                            root);
                    Walk walk{copied, source, in_chunks};
                    tbb::task_arena(threads).execute([&] {
                        walk.node(0, root.size(), 0, TriangleSplitter::kSource, bounds, 0);
                    });
                    const std::string where = c.name + ", options " + std::to_string(o) +
                                              (in_chunks ? ", in chunks, " : ", one pass, ") +
                                              std::to_string(threads) + " threads";
                    EXPECT_EQ(walk.mismatches, 0u) << where;
                    EXPECT_EQ(walk.nodes_in[TriangleSplitter::kSource], 1u) << where;
                    if (c.name.starts_with("cube under spans") && o == 0) {
                        // The root's spans split off by trades, read through them by both
                        // of its children.
                        EXPECT_EQ(walk.nodes_in[TriangleSplitter::kPatched], 2u) << where;
                    }
                }
            }
        }
    }
}

}  // namespace
}  // namespace glint
