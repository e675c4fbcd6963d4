#pragma once
// Two-way splits in one pass (dacrt_split.h). split_by_plane places each triangle on its
// side of a plane through the centroids (the midpoint split) and gathers both sides' bounds
// on the way, so a node costs one pass over its triangles where the binned split costs two;
// large nodes place fixed chunks in parallel after counting each chunk's sides
// (split_in_chunks). split_off_in_place_by moves a few triangles (a node's large ones) to
// the end of the node and writes nothing else. Bounds are exact in any order, so every result
// is that of one pass for any thread count. The tracer runs these passes through
// TriangleKernels, the baseline's below or its ISA's (simd/triangle_kernels_avx2.cpp and
// _avx512.cpp), which give the same bits.

#include <immintrin.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "glint/triangle.h"
#include "glint/triangle_grid.h"
#include "task_sync.h"
#include "triangle_bins.h"

namespace glint {

/// Triangles whose centroid (times 2, as Triangle::centroid2 gives it) on `axis` is below
/// `position` go left.
class SplitPlane {
public:
    SplitPlane(int axis, float position)
        : axis_(axis),
          position_(position),
          // centroid2 is a whole number of steps (at most 2 kSteps), below `position` if it
          // is below this one.
          threshold_(static_cast<std::uint32_t>(
              std::ceil(std::clamp(position, 0.0f, 2 * TriangleGrid::kSteps + 1)))),
          lo_offset_(offsetof(Triangle, lo) +
                     static_cast<std::size_t>(axis) * sizeof(std::uint16_t)) {}

    /// The middle of the longest axis of a centroid box.
    static SplitPlane midpoint(const Aabb& centroids) {
        const int axis = centroids.longest_axis();
        return {axis, 0.5f * (centroids.lo[axis] + centroids.hi[axis])};
    }

    int axis() const { return axis_; }
    float position() const { return position_; }
    /// Triangles whose centroid2 on axis() is below this whole number go left.
    std::uint32_t threshold() const { return threshold_; }

    /// t.centroid2(axis) < position, in integers, reading the axis's two bounds at a fixed
    /// offset instead of choosing among x, y and z for every triangle.
    bool goes_left(const Triangle& t) const {
        const char* bytes = reinterpret_cast<const char*>(&t);
        std::uint16_t lo, hi;
        std::memcpy(&lo, bytes + lo_offset_, sizeof lo);
        std::memcpy(&hi, bytes + lo_offset_ + sizeof(t.lo), sizeof hi);
        return std::uint32_t{lo} + hi < threshold_;
    }

private:
    static_assert(offsetof(Triangle, hi) == offsetof(Triangle, lo) + sizeof(Triangle::lo));
    int axis_;
    float position_;
    std::uint32_t threshold_;
    std::size_t lo_offset_;
};

/// Gathers the bounds of both sides, one triangle at a time, in SSE registers, with the
/// largest extent of any one triangle. add() branches on the side: the triangles of a node
/// come in runs of one side (on the full dragon the side changes at 5% of the triangles, on
/// the 11k-triangle one at 22%), and each side's bounds then stay in registers. The
/// branch-free form before it (the bounds in four sets in memory, the slot by arithmetic)
/// took 3.0 ns a triangle in cache where this takes 0.85 (the split alone, one thread).
class SideAccumulator {
public:
    void add(const Triangle& t, bool left) {
        const SseBox box(t);
        SseSide& side = left ? left_ : right_;
        side.bounds.extend(box.lo, box.hi, _mm_add_ps(box.lo, box.hi));
        side.largest = _mm_max_ps(side.largest, _mm_sub_ps(box.hi, box.lo));
    }

    /// The left side's bounds, then the right's.
    std::array<NodeBounds, 2> finish() const {
        return {left_.bounds.node_bounds(to_vec3(left_.largest)),
                right_.bounds.node_bounds(to_vec3(right_.largest))};
    }

private:
    struct SseSide {
        SseBounds bounds = SseBounds::empty();
        __m128 largest = _mm_setzero_ps();
    };
    SseSide left_, right_;
};

/// How a split divided a node's triangles.
struct SideSplit {
    std::size_t left_count;
    NodeBounds left, right;
};

/// What a scan for split_off_in_place_by found in a run of triangles: both sides' bounds, how
/// many go right, and the indices (in the node) of the first max_right that do.
struct RightScan {
    SideSplit sides{0, {}, {}};
    std::size_t right_count = 0;
    std::vector<std::size_t> right;
};

/// Scans tris[begin, end) one triangle at a time.
template <typename GoesRight>
void scan_right(std::span<const Triangle> tris, std::size_t begin, std::size_t end,
                const GoesRight& goes_right, std::size_t max_right, RightScan& out) {
    SideAccumulator sides;
    for (std::size_t i = begin; i < end; ++i) {
        const bool to_right = goes_right(tris[i]);
        sides.add(tris[i], !to_right);
        if (to_right && ++out.right_count <= max_right) out.right.push_back(i);
    }
    const std::array<NodeBounds, 2> bounds = sides.finish();
    out.sides = {end - begin - out.right_count, bounds[0], bounds[1]};
}

/// What split_off_in_place_by finds before it moves anything: both sides' bounds and how
/// many stay left, and the index of each triangle that goes right, ascending.
struct SplitOff {
    SideSplit sides;
    std::vector<std::size_t> right;
};

/// Scans n triangles for those that go right (in parallel chunks when there are many) and
/// returns what split_off_in_place_by would do with them, reading them only: nothing when
/// none or more than `max_right` go right. scan(begin, end, max_right, out) scans triangles
/// [begin, end) into a fresh RightScan. The result depends on the chunks' findings in chunk
/// order only, so it is the same for any thread count.
template <typename Scan>
std::optional<SplitOff> find_split_off(std::size_t n, std::size_t max_right, const Scan& scan) {
    const std::size_t chunks = std::max<std::size_t>(triangle_chunks(n), 1);
    std::vector<RightScan> scans(chunks);
    if (chunks == 1) {
        scan(0, n, max_right, scans[0]);
    } else {
        parallel_for_index(
            chunks,
            [&](std::size_t c) {
                const TriangleChunk chunk = triangle_chunk(c, n);
                scan(chunk.begin, chunk.end, max_right, scans[c]);
            },
            1);
    }
    SplitOff found{{0, {}, {}}, {}};
    for (const RightScan& s : scans) found.sides.left_count += s.sides.left_count;
    const std::size_t right_count = n - found.sides.left_count;
    if (right_count == 0 || right_count > max_right) return std::nullopt;
    for (const RightScan& s : scans) {
        found.sides.left.extend(s.sides.left);
        found.sides.right.extend(s.sides.right);
        found.right.insert(found.right.end(), s.right.begin(), s.right.end());
    }
    return found;
}

/// The places that trade triangles to carry out a SplitOff of n triangles: those already in
/// the last slots (right.size() of them) stay; each other slot there trades, in order, with
/// a triangle that goes right from before them. The pairs share no place.
inline std::vector<std::pair<std::size_t, std::size_t>> split_off_trades(const SplitOff& found,
                                                                         std::size_t n) {
    const std::vector<std::size_t>& right = found.right;
    const std::size_t left_count = found.sides.left_count;
    std::vector<std::pair<std::size_t, std::size_t>> trades;
    std::size_t mover = 0, settled = 0;
    const std::size_t first_settled = static_cast<std::size_t>(
        std::lower_bound(right.begin(), right.end(), left_count) - right.begin());
    for (std::size_t slot = left_count; slot < n; ++slot) {
        if (first_settled + settled < right.size() && right[first_settled + settled] == slot) {
            ++settled;
            continue;
        }
        trades.emplace_back(slot, right[mover++]);
    }
    return trades;
}

/// Moves the triangles that a scan picks to the end of `tris`, in place, when there are
/// between 1 and `max_right` of them, and finds both sides' bounds. One pass reads every
/// triangle (in parallel chunks when there are many) and only the moved ones are written:
/// isolating a node's few large triangles this way costs a read of the node, where a split
/// would write all of it to move a handful. Nothing is moved, and nothing returned, when
/// none or too many go right (find_split_off, split_off_trades).
template <typename Scan>
std::optional<SideSplit> split_off_in_place_by(std::span<Triangle> tris, std::size_t max_right,
                                               const Scan& scan) {
    const std::optional<SplitOff> found = find_split_off(tris.size(), max_right, scan);
    if (!found) return std::nullopt;
    for (const auto& [slot, from] : split_off_trades(*found, tris.size())) {
        std::swap(tris[slot], tris[from]);
    }
    return found->sides;
}

/// Writes tris[begin, end) to `out`: those that go left from out[left] up, in their order,
/// and the others from out[right - 1] down, in their order, calling seen(triangle,
/// goes_left) for each. Returns how many went left. It branches on the side, like
/// SideAccumulator, for the same reason: the sides come in runs.
template <typename GoesLeft, typename Seen>
std::size_t place_sides(std::span<const Triangle> tris, std::size_t begin, std::size_t end,
                        const GoesLeft& goes_left, Triangle* out, std::size_t left,
                        std::size_t right, Seen&& seen) {
    const std::size_t left_begin = left;
    for (std::size_t i = begin; i < end; ++i) {
        const Triangle& t = tris[i];
        if (goes_left(t)) {
            out[left++] = t;
            seen(t, true);
        } else {
            out[--right] = t;
            seen(t, false);
        }
    }
    return left - left_begin;
}

/// place_sides, and both sides' bounds.
template <typename GoesLeft>
SideSplit place_with_bounds(std::span<const Triangle> tris, std::size_t begin, std::size_t end,
                            const GoesLeft& goes_left, Triangle* out, std::size_t left,
                            std::size_t right) {
    SideAccumulator sides;
    const std::size_t left_count =
        place_sides(tris, begin, end, goes_left, out, left, right,
                    [&](const Triangle& t, bool to_left) { sides.add(t, to_left); });
    const std::array<NodeBounds, 2> bounds = sides.finish();
    return SideSplit{left_count, bounds[0], bounds[1]};
}

/// Writes `tris` to `out` (as many), the left ones from out[0] up and the others from the
/// end down, each side in its order (place_sides), and finds both sides' bounds. With
/// `in_parallel`, a node of several chunks counts each chunk's left ones first, so that every
/// chunk knows where its triangles go, then places the chunks in parallel; else one pass
/// places the node, which writes the same (the chunks' left ones follow each other from the
/// front, their right ones from the end) without the count's read of every triangle: a split
/// whose task has no idle thread to share it with gains nothing from chunks.
/// count_left(begin, end) counts the left ones of tris[begin, end); place(begin, end, left,
/// right, left_end, right_begin) places them from out[left] up and out[right - 1] down and
/// returns their SideSplit. Its slots are out[left, left_end) and out[right_begin, right):
/// no other call writes them, so it may write any of them before it writes a triangle
/// there (a chunk's are exactly its triangles' slots; one pass owns the whole node).
template <typename CountLeft, typename Place>
SideSplit split_in_chunks(std::size_t n, const CountLeft& count_left, const Place& place,
                          bool in_parallel) {
    const std::size_t chunks = triangle_chunks(n);
    if (chunks <= 1 || !in_parallel) return place(0, n, 0, n, n, 0);

    std::vector<std::size_t> left_before(chunks + 1, 0);
    parallel_for_index(
        chunks,
        [&](std::size_t c) {
            const TriangleChunk chunk = triangle_chunk(c, n);
            left_before[c + 1] = count_left(chunk.begin, chunk.end);
        },
        1);
    for (std::size_t c = 0; c < chunks; ++c) left_before[c + 1] += left_before[c];
    std::vector<SideSplit> parts(chunks);
    parallel_for_index(
        chunks,
        [&](std::size_t c) {
            const TriangleChunk chunk = triangle_chunk(c, n);
            const std::size_t right_before = chunk.begin - left_before[c];
            const std::size_t left_count = left_before[c + 1] - left_before[c];
            const std::size_t right_count = chunk.end - chunk.begin - left_count;
            parts[c] = place(chunk.begin, chunk.end, left_before[c], n - right_before,
                             left_before[c + 1], n - right_before - right_count);
        },
        1);
    SideSplit split{left_before[chunks], {}, {}};
    for (const SideSplit& part : parts) {
        split.left.extend(part.left);
        split.right.extend(part.right);
    }
    return split;
}

/// The passes over a run of a node's triangles, per ISA; every ISA's give the same bits
/// (simd/triangle_kernels_avx2.cpp, _avx512.cpp). For a plane: how many go left, and placing
/// them as split_in_chunks's `place` does (out[left, left_end) and out[right_begin, right)
/// are the call's own, to write before their triangles, or not at all). For large-triangle
/// isolation: scan_right by a LargeTest, with the indices offset by `first` (the run's place
/// in its node). And the bounds of a run.
struct TriangleKernels {
    std::size_t (*count_left)(std::span<const Triangle> tris, const SplitPlane& plane);
    SideSplit (*place)(std::span<const Triangle> tris, const SplitPlane& plane, Triangle* out,
                       std::size_t left, std::size_t right, std::size_t left_end,
                       std::size_t right_begin);
    void (*scan_large)(std::span<const Triangle> tris, std::size_t first,
                       const LargeTest& is_large, std::size_t max_right, RightScan& out);
    NodeBounds (*bounds)(std::span<const Triangle> tris);
};

/// The baseline x86-64 kernels, one triangle at a time.
inline std::size_t count_left_of_plane(std::span<const Triangle> tris, const SplitPlane& plane) {
    std::size_t left = 0;
    for (const Triangle& t : tris) left += plane.goes_left(t) ? 1 : 0;
    return left;
}
inline SideSplit place_by_plane(std::span<const Triangle> tris, const SplitPlane& plane,
                                Triangle* out, std::size_t left, std::size_t right,
                                std::size_t /*left_end*/, std::size_t /*right_begin*/) {
    return place_with_bounds(
        tris, 0, tris.size(), [&](const Triangle& t) { return plane.goes_left(t); }, out, left,
        right);
}
inline void scan_large(std::span<const Triangle> tris, std::size_t first,
                       const LargeTest& is_large, std::size_t max_right, RightScan& out) {
    scan_right(tris, 0, tris.size(), is_large, max_right, out);
    for (std::size_t& i : out.right) i += first;
}
inline constexpr TriangleKernels kBaselineTriangleKernels{count_left_of_plane, place_by_plane,
                                                          scan_large, bounds_of};

/// Writes `tris` to `out` (as many) by split_in_chunks, with a plane's kernels.
inline SideSplit split_by_plane(std::span<const Triangle> tris, Triangle* out,
                                const SplitPlane& plane, const TriangleKernels& kernels,
                                bool in_parallel = true) {
    return split_in_chunks(
        tris.size(),
        [&](std::size_t begin, std::size_t end) {
            return kernels.count_left(tris.subspan(begin, end - begin), plane);
        },
        [&](std::size_t begin, std::size_t end, std::size_t left, std::size_t right,
            std::size_t left_end, std::size_t right_begin) {
            return kernels.place(tris.subspan(begin, end - begin), plane, out, left, right,
                                 left_end, right_begin);
        },
        in_parallel);
}

/// The kernels' scan_large of `tris` by a LargeTest, as find_split_off scans.
inline auto large_scan(std::span<const Triangle> tris, const LargeTest& is_large,
                       const TriangleKernels& kernels) {
    return [tris, &is_large, &kernels](std::size_t begin, std::size_t end, std::size_t max,
                                       RightScan& out) {
        kernels.scan_large(tris.subspan(begin, end - begin), begin, is_large, max, out);
    };
}

/// split_off_in_place_by a LargeTest, with the kernels' scan.
inline std::optional<SideSplit> split_off_large(std::span<Triangle> tris,
                                                const LargeTest& is_large, std::size_t max_right,
                                                const TriangleKernels& kernels) {
    return split_off_in_place_by(tris, max_right, large_scan(tris, is_large, kernels));
}

/// What split_off_large would do with `tris`, found without writing them.
inline std::optional<SplitOff> find_large(std::span<const Triangle> tris,
                                          const LargeTest& is_large, std::size_t max_right,
                                          const TriangleKernels& kernels) {
    return find_split_off(tris.size(), max_right, large_scan(tris, is_large, kernels));
}

}  // namespace glint
