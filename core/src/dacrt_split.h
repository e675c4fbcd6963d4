#pragma once
// How the task-parallel tracer splits a node's triangles: the thesis's median, or a binned
// surface-area split, with large triangles isolated near the root (see DacrtOptions).

#include <algorithm>
#include <cstddef>
#include <optional>
#include <span>
#include <vector>

#include <immintrin.h>

#include "glint/dacrt.h"
#include "glint/ray.h"
#include "glint/triangle.h"

namespace glint {

/// What a node knows of its triangles: their union box and the box of their centroids
/// (centroids scaled by 2, as Triangle::centroid2 gives them).
struct NodeBounds {
    Aabb box;
    Aabb centroids;
};

inline NodeBounds bounds_of(std::span<const Triangle> triangles) {
    NodeBounds b;
    for (const Triangle& t : triangles) {
        b.box.extend(t.bounds);
        b.centroids.extend(t.bounds.lo + t.bounds.hi);
    }
    return b;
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
        const float lo = bounds.centroids.lo[axis];
        const float extent = bounds.centroids.hi[axis] - lo;
        const std::size_t mid = tri_begin + count / 2;
        const bool isolate = options_.isolate_large_triangles && depth < options_.isolate_max_depth;

        if (depth >= options_.balanced_below_depth) return split_at(tri_begin, mid, tri_end, axis);
        if (options_.split == DacrtSplit::binned_sah && extent > 0) {
            return split_binned_sah(tri_begin, tri_end, bounds, isolate, axis, lo, extent);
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

    // "Large": spans over half the node's box on the box's longest axis.
    struct LargeTest {
        int axis;
        float half;
        bool operator()(const Triangle& t) const { return t.bounds.hi[axis] - t.bounds.lo[axis] > half; }
    };
    static LargeTest large_test(const NodeBounds& bounds) {
        const int axis = bounds.box.longest_axis();
        return {axis, 0.5f * bounds.box.extent()[axis]};
    }
    static std::size_t count_large(std::span<const Triangle> tris, const NodeBounds& bounds) {
        return static_cast<std::size_t>(std::count_if(tris.begin(), tris.end(), large_test(bounds)));
    }

    // Splits the large triangles off when they are few (at most 1/8); nothing otherwise.
    std::optional<Split> split_large(std::size_t tri_begin, std::size_t tri_end,
                                     const NodeBounds& bounds, std::size_t large) {
        if (large == 0 || large > (tri_end - tri_begin) / 8) return std::nullopt;
        const LargeTest is_large = large_test(bounds);
        const std::span<Triangle> tris = range(tri_begin, tri_end);
        std::stable_partition(tris.begin(), tris.end(), [&](const Triangle& t) { return !is_large(t); });
        return split_at(tri_begin, tri_end - large, tri_end, is_large.axis);
    }

    // One pass bins the triangles (and counts the large ones); a second partitions them.
    Split split_binned_sah(std::size_t tri_begin, std::size_t tri_end, const NodeBounds& bounds,
                           bool isolate, int axis, float lo, float extent) {
        constexpr int kBins = 16;
        struct Bin {
            NodeBounds bounds;
            std::size_t count = 0;
        };
        Bin bins[kBins];
        const float scale = static_cast<float>(kBins) / extent;
        const auto bin_of = [&](const Triangle& t) {
            const int b = static_cast<int>((t.centroid2(axis) - lo) * scale);
            return b < 0 ? 0 : (b >= kBins ? kBins - 1 : b);
        };
        const LargeTest is_large = large_test(bounds);
        std::size_t large = 0;
        const std::span<Triangle> tris = range(tri_begin, tri_end);
        {
            // The boxes in SSE registers (x86-64's baseline), with minps/maxps: the same
            // a < b ? a : b as Aabb::extend. Two sets of bins, for even and odd triangles,
            // halve the chains of read-modify-writes on a bin that neighbouring triangles
            // (which tend to share one) would otherwise form.
            struct SseBin {
                __m128 box_lo, box_hi, centroid_lo, centroid_hi;
            };
            const __m128 inf = _mm_set1_ps(kInfinity), minus_inf = _mm_set1_ps(-kInfinity);
            SseBin sse[2][kBins];
            std::size_t counts[2][kBins] = {};
            for (auto& set : sse) {
                for (SseBin& b : set) b = {inf, minus_inf, inf, minus_inf};
            }
            for (std::size_t i = 0; i < tris.size(); ++i) {
                const Triangle& t = tris[i];
                // Lanes x, y, z of the box; lane 3 (hi.x, the id) is ignored.
                const __m128 box_lo = _mm_loadu_ps(&t.bounds.lo.x);
                const __m128 box_hi = _mm_loadu_ps(&t.bounds.hi.x);
                const __m128 centroid2 = _mm_add_ps(box_lo, box_hi);
                const int b = bin_of(t);
                SseBin& bin = sse[i & 1][b];
                ++counts[i & 1][b];
                bin.box_lo = _mm_min_ps(bin.box_lo, box_lo);
                bin.box_hi = _mm_max_ps(bin.box_hi, box_hi);
                bin.centroid_lo = _mm_min_ps(bin.centroid_lo, centroid2);
                bin.centroid_hi = _mm_max_ps(bin.centroid_hi, centroid2);
                large += is_large(t) ? 1 : 0;
            }
            const auto to_vec3 = [](__m128 v) {
                alignas(16) float f[4];
                _mm_store_ps(f, v);
                return Vec3{f[0], f[1], f[2]};
            };
            for (int b = 0; b < kBins; ++b) {
                bins[b].count = counts[0][b] + counts[1][b];
                const SseBin& even = sse[0][b];
                const SseBin& odd = sse[1][b];
                bins[b].bounds.box = {to_vec3(_mm_min_ps(even.box_lo, odd.box_lo)),
                                      to_vec3(_mm_max_ps(even.box_hi, odd.box_hi))};
                bins[b].bounds.centroids = {to_vec3(_mm_min_ps(even.centroid_lo, odd.centroid_lo)),
                                            to_vec3(_mm_max_ps(even.centroid_hi, odd.centroid_hi))};
            }
        }
        if (isolate) {
            if (auto split = split_large(tri_begin, tri_end, bounds, large)) return *split;
        }

        // Sweep: cost of cutting before bin s = half-area x count on each side.
        const auto half_area = [](const Aabb& b) {
            const Vec3 e = b.extent();
            return e.x * e.y + e.y * e.z + e.z * e.x;
        };
        float right_cost[kBins] = {};
        Aabb right;
        std::size_t right_count = 0;
        for (int s = kBins - 1; s > 0; --s) {
            right.extend(bins[s].bounds.box);
            right_count += bins[s].count;
            right_cost[s] = right_count ? half_area(right) * static_cast<float>(right_count) : 0;
        }
        Aabb left;
        std::size_t left_count = 0, best_left_count = 0;
        int best = 0;
        float best_cost = kInfinity;
        for (int s = 1; s < kBins; ++s) {
            left.extend(bins[s - 1].bounds.box);
            left_count += bins[s - 1].count;
            if (left_count == 0 || left_count == tris.size()) continue;
            const float cost = half_area(left) * static_cast<float>(left_count) + right_cost[s];
            if (cost < best_cost) {
                best_cost = cost;
                best = s;
                best_left_count = left_count;
            }
        }
        if (best == 0) return split_at(tri_begin, tri_begin + tris.size() / 2, tri_end, axis);

        std::partition(tris.begin(), tris.end(), [&](const Triangle& t) { return bin_of(t) < best; });
        Split split{tri_begin + best_left_count, axis, {}, {}};
        for (int b = 0; b < kBins; ++b) {
            NodeBounds& side = b < best ? split.left : split.right;
            side.box.extend(bins[b].bounds.box);
            side.centroids.extend(bins[b].bounds.centroids);
        }
        return split;
    }

    std::vector<Triangle>& triangles_;
    const DacrtOptions& options_;
};

}  // namespace glint
