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
    const std::size_t chunks = (from.size() + kParallelTriangleChunk - 1) / kParallelTriangleChunk;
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
/// concurrent tasks split disjoint ranges.
class TriangleSplitter {
public:
    TriangleSplitter(std::vector<Triangle>& triangles, const DacrtOptions& options)
        : triangles_(triangles), options_(options) {}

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
        // A stable partition that buffers only the few large ones (std::stable_partition
        // would allocate a buffer of the whole range).
        std::vector<Triangle> large_ones;
        large_ones.reserve(large);
        auto small_end = tris.begin();
        for (const Triangle& t : tris) {
            if (is_large(t)) {
                large_ones.push_back(t);
            } else {
                *small_end++ = t;
            }
        }
        std::copy(large_ones.begin(), large_ones.end(), small_end);
        return split_at(tri_begin, tri_end - large, tri_end, is_large.axis);
    }

    // One pass bins the triangles (and counts the large ones); a second partitions them.
    Split split_binned_sah(std::size_t tri_begin, std::size_t tri_end, const NodeBounds& bounds,
                           bool isolate) {
        const BinGrid grid(bounds);
        const std::span<Triangle> tris = range(tri_begin, tri_end);
        const NodeBins bins = bin_triangles(tris, bounds);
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

        std::partition(tris.begin(), tris.end(), [&](const Triangle& t) { return grid.bin_of(t) < best; });
        Split split{tri_begin + best_left_count, grid.axis, {}, {}};
        for (int b = 0; b < kSplitBins; ++b) {
            NodeBounds& side = b < best ? split.left : split.right;
            side.extend(bins.bounds[b]);
        }
        return split;
    }

    std::vector<Triangle>& triangles_;
    const DacrtOptions& options_;
};

}  // namespace glint
