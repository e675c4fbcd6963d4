#pragma once
// How the task-parallel tracer splits a node's triangles: the thesis's median, a binned
// surface-area split, or the midpoint in one pass, with large triangles isolated near the
// root (see DacrtOptions).

#include <algorithm>
#include <cstddef>
#include <optional>
#include <span>
#include <vector>

#include "glint/dacrt.h"
#include "glint/ray.h"
#include "glint/triangle.h"
#include "plane_split.h"
#include "triangle_bins.h"

namespace glint {

/// bounds_of(from) (by the kernels' bounds), in parallel chunks, reading them only: the
/// tracer's root, which it splits where it is (TriangleSplitter::kSource).
inline NodeBounds bounds_in_chunks(std::span<const Triangle> from,
                                   const TriangleKernels& kernels = kBaselineTriangleKernels) {
    const std::size_t chunks = triangle_chunks(from.size());
    std::vector<NodeBounds> partial(chunks);
    parallel_for_index(
        chunks,
        [&](std::size_t c) {
            const TriangleChunk chunk = triangle_chunk(c, from.size());
            partial[c] = kernels.bounds(from.subspan(chunk.begin, chunk.end - chunk.begin));
        },
        1);
    NodeBounds bounds;
    for (const NodeBounds& b : partial) bounds.extend(b);
    return bounds;
}

/// Copies `from` into `to` and returns its bounds: a root in array 0, for a
/// TriangleSplitter without a source (the triangle-pass benchmark's).
inline NodeBounds copy_with_bounds(std::span<const Triangle> from, std::vector<Triangle>& to,
                                   const TriangleKernels& kernels = kBaselineTriangleKernels) {
    to.assign(from.begin(), from.end());
    return bounds_in_chunks(to, kernels);
}

/// Splits ranges of two triangle arrays of the same size. A node's triangles are the range
/// [begin, end) of one of them (`array`, 0 or 1); a split that moves them writes its
/// children's into the same range of the other array, which is free there, so that nothing
/// is copied back; a split in place leaves them where they are. The recursion owns the
/// arrays, and concurrent tasks split disjoint ranges. A midpoint split whose caller asks
/// places a large node in parallel chunks (split_in_chunks); one that has no idle thread to
/// share it with places it in one pass.
///
/// The tracer's root is the caller's triangles themselves, read only (kSource), so that a
/// frame does not copy them first: a midpoint split of the root places them straight into
/// array 0, and the root's large triangles are split off by a list of the trades that
/// split_off_large would make (kPatched: the root's triangles with those trades made, read
/// through the list), whose children's midpoint splits place them into array 0 in turn.
/// Any other split of such a node first copies it into array 0 (materialize). Each node
/// then holds, bit for bit, the triangles that a copy of the root into array 0 would have
/// given it, in their order (below a split placed from the root, in the other array).
class TriangleSplitter {
public:
    static constexpr int kSource = 2, kPatched = 3;

    /// `source`: the triangles that kSource names (and kPatched, through the trades).
    TriangleSplitter(std::vector<Triangle>& first, std::vector<Triangle>& second,
                     const DacrtOptions& options, const TriangleKernels& kernels,
                     std::span<const Triangle> source = {})
        : arrays_{&first, &second}, source_(source), options_(options), kernels_(kernels) {}

    struct Split {
        std::size_t mid;  // triangles [begin, mid) go left, [mid, end) right
        int axis;         // the axis that orders the children for near-first traversal
        NodeBounds left, right;
        int array;  // the array that holds the children's triangles
    };

    /// A node's triangles in array 0 or 1.
    std::span<Triangle> range(int array, std::size_t begin, std::size_t end) {
        return std::span(*arrays_[array]).subspan(begin, end - begin);
    }

    /// A node's triangles in any array, for a leaf to read: a kPatched node is copied into
    /// array 0 first (a kSource one is read where it is).
    std::span<const Triangle> leaf_range(int array, std::size_t begin, std::size_t end) {
        if (array == kSource) return source_.subspan(begin, end - begin);
        if (array == kPatched) array = materialize(array, begin, end);
        return range(array, begin, end);
    }

    // Partitions the node's triangles and says where the halves meet. `in_chunks`: whether
    // other threads may help with a midpoint split (split_in_chunks).
    Split choose(std::size_t tri_begin, std::size_t tri_end, int array, const NodeBounds& bounds,
                 std::size_t depth, bool in_chunks) {
        const bool isolate = options_.isolate_large_triangles && depth < options_.isolate_max_depth;
        if (array == kSource || array == kPatched) {
            if (auto split = choose_unmoved(tri_begin, tri_end, array, bounds, depth, isolate,
                                            in_chunks)) {
                return *split;
            }
            array = materialize(array, tri_begin, tri_end);
        }
        const std::span<Triangle> tris = range(array, tri_begin, tri_end);
        const std::size_t count = tris.size();
        const int axis = bounds.centroids.longest_axis();
        const float extent = bounds.centroids.hi[axis] - bounds.centroids.lo[axis];
        const std::size_t mid = tri_begin + count / 2;

        if (depth >= options_.balanced_below_depth) {
            return split_at(tri_begin, mid, tri_end, array, axis);
        }
        if (options_.split == DacrtSplit::midpoint && extent > 0) {
            return split_midpoint(tri_begin, tri_end, array, bounds, isolate,
                                  in_chunks);
        }
        if (options_.split == DacrtSplit::binned_sah && extent > 0) {
            return split_binned_sah(tri_begin, tri_end, array, bounds, isolate);
        }
        if (isolate) {
            if (auto split = split_large(tri_begin, tri_end, array, bounds)) return *split;
        }
        if (!(extent > 0)) {  // any split is as good
            return split_at(tri_begin, mid, tri_end, array, axis);
        }
        std::nth_element(tris.begin(), tris.begin() + static_cast<std::ptrdiff_t>(count / 2),
                         tris.end(), [axis](const Triangle& a, const Triangle& b) {
                             return a.centroid2(axis) < b.centroid2(axis);
                         });
        return split_at(tri_begin, mid, tri_end, array, axis);
    }

private:
    // A kSource or kPatched node's midpoint split without copying it first: its large
    // triangles split off by trades (a kSource node), or its triangles placed into array 0
    // from where they are. Nothing for any other split, which needs the node in an array.
    std::optional<Split> choose_unmoved(std::size_t tri_begin, std::size_t tri_end, int array,
                                        const NodeBounds& bounds, std::size_t depth,
                                        bool isolate, bool in_chunks) {
        const int axis = bounds.centroids.longest_axis();
        const float extent = bounds.centroids.hi[axis] - bounds.centroids.lo[axis];
        if (options_.split != DacrtSplit::midpoint || !(extent > 0) ||
            depth >= options_.balanced_below_depth) {
            return std::nullopt;
        }
        const std::size_t count = tri_end - tri_begin;
        if (isolate && may_hold_large(bounds)) {
            if (array == kPatched) return std::nullopt;  // trades of trades: copy first
            const LargeTest is_large(bounds);
            const std::optional<SplitOff> found = find_large(
                source_.subspan(tri_begin, count), is_large, count / 8, kernels_);
            if (found) {
                patches_.clear();
                for (const auto& [slot, from] : split_off_trades(*found, count)) {
                    patches_.push_back({tri_begin + slot, tri_begin + from});
                    patches_.push_back({tri_begin + from, tri_begin + slot});
                }
                std::sort(patches_.begin(), patches_.end(),
                          [](const Patch& a, const Patch& b) { return a.place < b.place; });
                return Split{tri_begin + found->sides.left_count, is_large.axis,
                             found->sides.left, found->sides.right, kPatched};
            }
        }
        const SplitPlane plane = SplitPlane::midpoint(bounds.centroids);
        Triangle* const out = arrays_[0]->data() + tri_begin;
        const SideSplit sides =
            array == kSource
                ? split_by_plane(source_.subspan(tri_begin, count), out, plane, kernels_,
                                 in_chunks)
                : split_patched_by_plane(tri_begin, count, out, plane, in_chunks);
        if (sides.left_count == 0 || sides.left_count == count) {
            // As split_midpoint: the centroids are too close, halve by index.
            return split_at(tri_begin, tri_begin + count / 2, tri_end, 0, plane.axis());
        }
        return Split{tri_begin + sides.left_count, plane.axis(), sides.left, sides.right, 0};
    }

    // split_by_plane of the kPatched triangles [first, first + n), run by run of the source.
    SideSplit split_patched_by_plane(std::size_t first, std::size_t n, Triangle* out,
                                     const SplitPlane& plane, bool in_chunks) const {
        return split_in_chunks(
            n,
            [&](std::size_t begin, std::size_t end) {
                std::size_t left = 0;
                for_each_patched_run(first + begin, first + end,
                                     [&](std::span<const Triangle> run) {
                                         left += kernels_.count_left(run, plane);
                                     });
                return left;
            },
            [&](std::size_t begin, std::size_t end, std::size_t left, std::size_t right,
                std::size_t left_end, std::size_t right_begin) {
                SideSplit placed{0, {}, {}};
                for_each_patched_run(first + begin, first + end,
                                     [&](std::span<const Triangle> run) {
                                         const SideSplit part = kernels_.place(
                                             run, plane, out, left, right, left_end, right_begin);
                                         left += part.left_count;
                                         right -= run.size() - part.left_count;
                                         placed.left_count += part.left_count;
                                         placed.left.extend(part.left);
                                         placed.right.extend(part.right);
                                     });
                return placed;
            },
            in_chunks);
    }

    // body(run) for the kPatched triangles [begin, end) in order, as spans of the source:
    // the stretches between traded places, and each traded place's triangle alone.
    template <typename Body>
    void for_each_patched_run(std::size_t begin, std::size_t end, Body&& body) const {
        auto patch = std::lower_bound(
            patches_.begin(), patches_.end(), begin,
            [](const Patch& p, std::size_t place) { return p.place < place; });
        for (std::size_t at = begin; at < end;) {
            const std::size_t next = patch != patches_.end() && patch->place < end ? patch->place
                                                                                   : end;
            if (at < next) body(source_.subspan(at, next - at));
            if (next == end) break;
            body(source_.subspan(patch->from, 1));
            at = next + 1;
            ++patch;
        }
    }

    // Copies a kSource or kPatched node into array 0, where it then is; returns 0.
    int materialize(int array, std::size_t begin, std::size_t end) {
        Triangle* const out = arrays_[0]->data();
        const std::size_t n = end - begin, chunks = triangle_chunks(n);
        parallel_for_index(
            chunks,
            [&](std::size_t c) {
                const TriangleChunk chunk = triangle_chunk(c, n);
                std::copy_n(source_.begin() + static_cast<std::ptrdiff_t>(begin + chunk.begin),
                            chunk.end - chunk.begin, out + begin + chunk.begin);
            },
            1);
        if (array == kPatched) {
            for (const Patch& p : patches_) {
                if (p.place >= begin && p.place < end) out[p.place] = source_[p.from];
            }
        }
        return 0;
    }

    // A split at `mid` of triangles already in place in `array`; the children's bounds by a
    // pass each.
    Split split_at(std::size_t tri_begin, std::size_t mid, std::size_t tri_end, int array,
                   int axis) {
        return {mid, axis, bounds_of(range(array, tri_begin, mid)),
                bounds_of(range(array, mid, tri_end)), array};
    }

    // Splits the large triangles off, in place to the end of the node, when they are few (at
    // most 1/8); nothing otherwise.
    std::optional<Split> split_large(std::size_t tri_begin, std::size_t tri_end, int array,
                                     const NodeBounds& bounds) {
        const LargeTest is_large(bounds);
        const std::optional<SideSplit> sides = split_off_large(
            range(array, tri_begin, tri_end), is_large, (tri_end - tri_begin) / 8, kernels_);
        if (!sides) return std::nullopt;
        return Split{tri_begin + sides->left_count, is_large.axis, sides->left, sides->right,
                     array};
    }

    // One pass places the triangles by the midpoint of the centroids' longest axis and finds
    // both sides' bounds (after splitting off the large triangles, where there may be some).
    Split split_midpoint(std::size_t tri_begin, std::size_t tri_end, int array,
                         const NodeBounds& bounds, bool isolate, bool in_chunks) {
        if (isolate && may_hold_large(bounds)) {
            if (auto split = split_large(tri_begin, tri_end, array, bounds)) return *split;
        }
        const std::span<Triangle> tris = range(array, tri_begin, tri_end);
        const SplitPlane plane = SplitPlane::midpoint(bounds.centroids);
        const SideSplit sides =
            split_by_plane(tris, range(1 - array, tri_begin, tri_end).data(), plane, kernels_,
                           in_chunks);
        if (sides.left_count == 0 || sides.left_count == tris.size()) {
            // The centroids are too close for the midpoint to fall between them (a float
            // apart): halve by index instead.
            return split_at(tri_begin, tri_begin + tris.size() / 2, tri_end, 1 - array,
                            plane.axis());
        }
        return {tri_begin + sides.left_count, plane.axis(), sides.left, sides.right, 1 - array};
    }

    // One pass bins the triangles (and counts the large ones); a second partitions them.
    Split split_binned_sah(std::size_t tri_begin, std::size_t tri_end, int array,
                           const NodeBounds& bounds, bool isolate) {
        const BinGrid grid(bounds);
        const std::span<Triangle> tris = range(array, tri_begin, tri_end);
        const ChunkedBins chunked = bin_triangles(tris, bounds);
        const NodeBins& bins = chunked.total;
        if (isolate && bins.large > 0 && bins.large <= tris.size() / 8) {
            if (auto split = split_large(tri_begin, tri_end, array, bounds)) return *split;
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
        if (best == 0) {
            return split_at(tri_begin, tri_begin + tris.size() / 2, tri_end, array, grid.axis);
        }

        partition_by_bin(tris, range(1 - array, tri_begin, tri_end).data(), grid, best, chunked);
        Split split{tri_begin + best_left_count, grid.axis, {}, {}, 1 - array};
        for (int b = 0; b < kSplitBins; ++b) {
            NodeBounds& side = b < best ? split.left : split.right;
            side.extend(bins.bounds[b]);
        }
        return split;
    }

    // Writes `tris` to `out` by place_sides (plane_split.h): those of bins below `best`
    // first, the others from the end down. A node of several chunks places them in
    // parallel, each chunk from its own bins' counts.
    static void partition_by_bin(std::span<const Triangle> tris, Triangle* out, const BinGrid& grid,
                                 int best, const ChunkedBins& bins) {
        const auto goes_left = [&](const Triangle& t) { return grid.bin_of(t) < best; };
        const auto place = [&](std::size_t begin, std::size_t end, std::size_t left,
                               std::size_t right) {
            place_sides(tris, begin, end, goes_left, out, left, right,
                        [](const Triangle&, bool) {});
        };
        const std::size_t n = tris.size();
        if (bins.chunks.empty()) {
            place(0, n, 0, n);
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
        parallel_for_index(
            chunks,
            [&](std::size_t c) {
                const TriangleChunk chunk = triangle_chunk(c, n);
                place(chunk.begin, chunk.end, left_before[c], n - right_before[c]);
            },
            1);
    }

    // A place of the kPatched triangles, and the source triangle that is there.
    struct Patch {
        std::size_t place, from;
    };

    std::vector<Triangle>* arrays_[2];
    std::span<const Triangle> source_;
    std::vector<Patch> patches_;  // sorted by place
    const DacrtOptions& options_;
    TriangleKernels kernels_;
};

}  // namespace glint
