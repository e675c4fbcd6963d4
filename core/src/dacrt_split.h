#pragma once
// How the task-parallel tracer splits a node's triangles: the thesis's median, or a binned
// surface-area split, with large triangles isolated near the root (see DacrtOptions).

#include <algorithm>
#include <cstddef>
#include <optional>
#include <span>
#include <vector>

#include "glint/dacrt.h"
#include "glint/ray.h"
#include "glint/triangle.h"
#include "triangle_bins.h"

namespace glint {

inline NodeBounds bounds_of(std::span<const Triangle> triangles) {
    NodeBounds b;
    for (const Triangle& t : triangles) {
        b.box.extend(t.bounds);
        b.centroids.extend(t.bounds.lo + t.bounds.hi);
    }
    return b;
}

/// Copies `from` into `to` and returns bounds_of(to), in parallel chunks: the root's share
/// of a frame that would otherwise run on one thread while the others wait.
inline NodeBounds copy_with_bounds(std::span<const Triangle> from, std::vector<Triangle>& to) {
    to.resize(from.size());
    const std::size_t chunks = triangle_chunks(from.size());
    std::vector<NodeBounds> partial(chunks);
    parallel_for_index(chunks, [&](std::size_t c) {
        const std::size_t begin = c * kParallelTriangleChunk;
        const std::size_t n = std::min(from.size() - begin, kParallelTriangleChunk);
        std::copy_n(from.begin() + static_cast<std::ptrdiff_t>(begin), n,
                    to.begin() + static_cast<std::ptrdiff_t>(begin));
        partial[c] = bounds_of(std::span(to).subspan(begin, n));
    }, 1);
    NodeBounds bounds;
    for (const NodeBounds& b : partial) bounds.extend(b);
    return bounds;
}

/// Partitions ranges of one triangle array in place; the recursion owns the array, and
/// concurrent tasks split disjoint ranges. `scratch` is an array of the same size, whose
/// range of a node is free while the node splits.
class TriangleSplitter {
public:
    TriangleSplitter(std::vector<Triangle>& triangles, std::vector<Triangle>& scratch,
                     const DacrtOptions& options)
        : triangles_(triangles), scratch_(scratch), options_(options) {}

    struct Split {
        std::size_t mid;  // triangles [begin, mid) go left, [mid, end) right
        int axis;         // the axis that orders the children for near-first traversal
        NodeBounds left, right;
    };

    // Partitions the node's triangles in place and says where the halves meet.
    Split choose(std::size_t tri_begin, std::size_t tri_end, const NodeBounds& bounds,
                 std::size_t depth) {
        const std::span<Triangle> tris = range(tri_begin, tri_end);
        const std::size_t count = tris.size();
        const int axis = bounds.centroids.longest_axis();
        const float extent = bounds.centroids.hi[axis] - bounds.centroids.lo[axis];
        const std::size_t mid = tri_begin + count / 2;
        const bool isolate = options_.isolate_large_triangles && depth < options_.isolate_max_depth;

        if (depth >= options_.balanced_below_depth) return split_at(tri_begin, mid, tri_end, axis);
        if (options_.split == DacrtSplit::binned_sah && extent > 0) {
            return split_binned_sah(tri_begin, tri_end, bounds, isolate);
        }
        if (isolate) {
            if (auto split = split_large(tri_begin, tri_end, bounds, count_large(tris, bounds))) {
                return *split;
            }
        }
        if (!(extent > 0)) return split_at(tri_begin, mid, tri_end, axis);  // any split is as good
        std::nth_element(tris.begin(), tris.begin() + static_cast<std::ptrdiff_t>(count / 2),
                         tris.end(), [axis](const Triangle& a, const Triangle& b) {
                             return a.centroid2(axis) < b.centroid2(axis);
                         });
        return split_at(tri_begin, mid, tri_end, axis);
    }

private:
    std::span<Triangle> range(std::size_t begin, std::size_t end) {
        return std::span(triangles_).subspan(begin, end - begin);
    }

    // A split at `mid` of triangles already in place; the children's bounds by a pass each.
    Split split_at(std::size_t tri_begin, std::size_t mid, std::size_t tri_end, int axis) {
        return {mid, axis, bounds_of(range(tri_begin, mid)), bounds_of(range(mid, tri_end))};
    }

    static std::size_t count_large(std::span<const Triangle> tris, const NodeBounds& bounds) {
        return static_cast<std::size_t>(std::count_if(tris.begin(), tris.end(), LargeTest(bounds)));
    }

    // Splits the large triangles off when they are few (at most 1/8); nothing otherwise.
    std::optional<Split> split_large(std::size_t tri_begin, std::size_t tri_end,
                                     const NodeBounds& bounds, std::size_t large) {
        if (large == 0 || large > (tri_end - tri_begin) / 8) return std::nullopt;
        const LargeTest is_large(bounds);
        const std::span<Triangle> tris = range(tri_begin, tri_end);
        Triangle* const out = scratch_.data() + tri_begin;
        place_triangles(tris, 0, tris.size(), [&](const Triangle& t) { return !is_large(t); }, out, 0,
                        tris.size() - large);
        std::copy_n(out, tris.size(), tris.begin());
        return split_at(tri_begin, tri_end - large, tri_end, is_large.axis);
    }

    // One pass bins the triangles (and counts the large ones); a second partitions them.
    Split split_binned_sah(std::size_t tri_begin, std::size_t tri_end, const NodeBounds& bounds,
                           bool isolate) {
        const BinGrid grid(bounds);
        const std::span<Triangle> tris = range(tri_begin, tri_end);
        const ChunkedBins chunked = bin_triangles(tris, bounds);
        const NodeBins& bins = chunked.total;
        if (isolate) {
            if (auto split = split_large(tri_begin, tri_end, bounds, bins.large)) return *split;
        }

        // Sweep: cost of cutting before bin s = half-area x count on each side.
        const auto half_area = [](const Aabb& b) {
            const Vec3 e = b.extent();
            return e.x * e.y + e.y * e.z + e.z * e.x;
        };
        float right_cost[kSplitBins] = {};
        Aabb right;
        std::size_t right_count = 0;
        for (int s = kSplitBins - 1; s > 0; --s) {
            right.extend(bins.bounds[s].box);
            right_count += bins.count[s];
            right_cost[s] = right_count ? half_area(right) * static_cast<float>(right_count) : 0;
        }
        Aabb left;
        std::size_t left_count = 0, best_left_count = 0;
        int best = 0;
        float best_cost = kInfinity;
        for (int s = 1; s < kSplitBins; ++s) {
            left.extend(bins.bounds[s - 1].box);
            left_count += bins.count[s - 1];
            if (left_count == 0 || left_count == tris.size()) continue;
            const float cost = half_area(left) * static_cast<float>(left_count) + right_cost[s];
            if (cost < best_cost) {
                best_cost = cost;
                best = s;
                best_left_count = left_count;
            }
        }
        if (best == 0) return split_at(tri_begin, tri_begin + tris.size() / 2, tri_end, grid.axis);

        partition_by_bin(tri_begin, tri_end, grid, best, best_left_count, chunked);
        Split split{tri_begin + best_left_count, grid.axis, {}, {}};
        for (int b = 0; b < kSplitBins; ++b) {
            NodeBounds& side = b < best ? split.left : split.right;
            side.extend(bins.bounds[b]);
        }
        return split;
    }

    // Writes tris[begin, end) to `out`, those that go left from index `left` on and the
    // others from index `right` on, each side in its order, with no branch per triangle
    // (std::partition mispredicts about every other one). The splits partition through the
    // node's range of the scratch array, then copy it back.
    template <typename GoesLeft>
    static void place_triangles(std::span<const Triangle> tris, std::size_t begin, std::size_t end,
                                GoesLeft goes_left, Triangle* out, std::size_t left, std::size_t right) {
        for (std::size_t i = begin; i < end; ++i) {
            const bool to_left = goes_left(tris[i]);
            out[to_left ? left : right] = tris[i];
            left += to_left ? 1 : 0;
            right += to_left ? 0 : 1;
        }
    }

    // Moves the triangles of bins below `best` (left_count of them) to the front and the
    // others behind them, each side in its order. A node of several chunks places them in
    // parallel, each from its own counts.
    void partition_by_bin(std::size_t tri_begin, std::size_t tri_end, const BinGrid& grid,
                          int best, std::size_t left_count, const ChunkedBins& bins) {
        const std::span<Triangle> tris = range(tri_begin, tri_end);
        Triangle* const out = scratch_.data() + tri_begin;
        const auto goes_left = [&](const Triangle& t) { return grid.bin_of(t) < best; };
        const auto place = [&](std::size_t begin, std::size_t end, std::size_t left, std::size_t right) {
            place_triangles(tris, begin, end, goes_left, out, left, right);
        };
        if (bins.chunks.empty()) {
            place(0, tris.size(), 0, left_count);
            std::copy_n(out, tris.size(), tris.begin());
            return;
        }
        const std::size_t chunks = bins.chunks.size();
        std::vector<std::size_t> left_before(chunks), right_before(chunks);
        for (std::size_t c = 0, left = 0, right = 0; c < chunks; ++c) {
            left_before[c] = left;
            right_before[c] = right;
            std::size_t chunk_left = 0, chunk_all = 0;
            for (int b = 0; b < kSplitBins; ++b) {
                chunk_left += b < best ? bins.chunks[c].count[b] : 0;
                chunk_all += bins.chunks[c].count[b];
            }
            left += chunk_left;
            right += chunk_all - chunk_left;
        }
        const auto chunk_end = [&](std::size_t c) {
            return std::min(tris.size(), (c + 1) * kParallelTriangleChunk);
        };
        parallel_for_index(chunks, [&](std::size_t c) {
            place(c * kParallelTriangleChunk, chunk_end(c), left_before[c], left_count + right_before[c]);
        }, 1);
        parallel_for_index(chunks, [&](std::size_t c) {
            const std::size_t begin = c * kParallelTriangleChunk;
            std::copy_n(out + begin, chunk_end(c) - begin, tris.begin() + static_cast<std::ptrdiff_t>(begin));
        }, 1);
    }

    std::vector<Triangle>& triangles_;
    std::vector<Triangle>& scratch_;
    const DacrtOptions& options_;
};

}  // namespace glint
