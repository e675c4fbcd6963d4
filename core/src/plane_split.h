#pragma once
// Two-way splits in one pass (dacrt_split.h): each triangle goes to its side, by its
// centroid against a plane (the midpoint split) or by size (isolating large
// triangles), and both sides' bounds are gathered while the triangles are placed, so a node
// costs one pass over its triangles where the binned split costs two. Large nodes place
// fixed chunks in parallel after counting each chunk's sides; bounds are exact in any
// order, so the result is that of one pass for any thread count.

#include <immintrin.h>

#include <array>
#include <cstddef>
#include <cstring>
#include <span>
#include <vector>

#include "glint/triangle.h"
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
          lo_offset_(offsetof(Triangle, bounds) + offsetof(Aabb, lo) +
                     static_cast<std::size_t>(axis) * sizeof(float)) {}

    /// The middle of the longest axis of a centroid box.
    static SplitPlane midpoint(const Aabb& centroids) {
        const int axis = centroids.longest_axis();
        return {axis, 0.5f * (centroids.lo[axis] + centroids.hi[axis])};
    }

    int axis() const { return axis_; }
    float position() const { return position_; }

    /// t.centroid2(axis) < position, reading the axis's two floats at a fixed offset instead
    /// of choosing among x, y and z for every triangle.
    bool goes_left(const Triangle& t) const {
        const char* bytes = reinterpret_cast<const char*>(&t);
        float lo, hi;
        std::memcpy(&lo, bytes + lo_offset_, sizeof lo);
        std::memcpy(&hi, bytes + lo_offset_ + sizeof(Vec3), sizeof hi);
        return lo + hi < position_;
    }

private:
    static_assert(sizeof(Vec3) == 3 * sizeof(float), "Vec3: three packed floats");
    int axis_;
    float position_;
    std::size_t lo_offset_;
};

/// Gathers the bounds of both sides, one triangle at a time, in SSE registers like
/// BinAccumulator (and, like it, in four sets taken in turn, so that consecutive triangles
/// of one side do not wait for each other's read-modify-write), with the largest extent of
/// any one triangle.
class SideAccumulator {
public:
    SideAccumulator() {
        for (auto& set : sets_) {
            for (SseSide& side : set) side = {SseBounds::empty(), _mm_setzero_ps()};
        }
    }

    void add(const Triangle& t, bool left) {
        // Lanes x, y, z; lane 3 (hi.x, or the id) is ignored.
        const __m128 box_lo = _mm_loadu_ps(&t.bounds.lo.x);
        const __m128 box_hi = _mm_loadu_ps(&t.bounds.hi.x);
        SseSide& side = sets_[added_++ % kSets][left ? 0 : 1];
        side.bounds.extend(box_lo, box_hi, _mm_add_ps(box_lo, box_hi));
        side.largest = _mm_max_ps(side.largest, _mm_sub_ps(box_hi, box_lo));
    }

    /// The left side's bounds, then the right's.
    std::array<NodeBounds, 2> finish() const {
        std::array<NodeBounds, 2> sides;
        for (int s = 0; s < 2; ++s) {
            SseSide merged = sets_[0][s];
            for (std::size_t set = 1; set < kSets; ++set) {
                merged.bounds.extend(sets_[set][s].bounds);
                merged.largest = _mm_max_ps(merged.largest, sets_[set][s].largest);
            }
            sides[s] = merged.bounds.node_bounds(to_vec3(merged.largest));
        }
        return sides;
    }

private:
    static constexpr std::size_t kSets = 4;
    struct SseSide {
        SseBounds bounds;
        __m128 largest;
    };

    SseSide sets_[kSets][2];
    std::size_t added_ = 0;
};

/// How split_by divided a node's triangles.
struct SideSplit {
    std::size_t left_count;
    NodeBounds left, right;
};

/// How many of `tris` satisfy `pred`, counted in parallel chunks when there are many.
template <typename Pred>
std::size_t count_triangles(std::span<const Triangle> tris, const Pred& pred) {
    const auto count = [&](std::size_t begin, std::size_t end) {
        std::size_t k = 0;
        for (std::size_t i = begin; i < end; ++i) k += pred(tris[i]) ? 1 : 0;
        return k;
    };
    const std::size_t chunks = triangle_chunks(tris.size());
    if (chunks <= 1) return count(0, tris.size());
    std::vector<std::size_t> per_chunk(chunks);
    parallel_for_index(
        chunks,
        [&](std::size_t c) {
            const TriangleChunk chunk = triangle_chunk(c, tris.size());
            per_chunk[c] = count(chunk.begin, chunk.end);
        },
        1);
    std::size_t total = 0;
    for (std::size_t k : per_chunk) total += k;
    return total;
}

/// Writes tris[begin, end) to `out`: those that go left from out[left] up, in their order,
/// and the others from out[right - 1] down, in their order, with no branch per triangle (a
/// partition that branches mispredicts about every other triangle), calling
/// seen(triangle, goes_left) for each. Returns how many went left.
template <typename GoesLeft, typename Seen>
std::size_t place_sides(std::span<const Triangle> tris, std::size_t begin, std::size_t end,
                        const GoesLeft& goes_left, Triangle* out, std::size_t left,
                        std::size_t right, Seen&& seen) {
    const std::size_t left_begin = left;
    for (std::size_t i = begin; i < end; ++i) {
        const bool to_left = goes_left(tris[i]);
        // The slot by arithmetic: written as a choice, GCC 12 branches on it.
        const std::size_t go_left = to_left ? 1 : 0;
        right -= 1 - go_left;
        out[right + (left - right) * go_left] = tris[i];
        left += go_left;
        seen(tris[i], to_left);
    }
    return left - left_begin;
}

/// Writes `tris` to `out` (as many) by place_sides, and finds both sides' bounds on the way.
template <typename GoesLeft>
SideSplit split_by(std::span<const Triangle> tris, Triangle* out, const GoesLeft& goes_left) {
    const std::size_t n = tris.size();
    // Places tris[begin, end): left ones from index `left` up, right ones from `right` - 1
    // down.
    const auto place = [&](std::size_t begin, std::size_t end, std::size_t left,
                           std::size_t right) {
        SideAccumulator sides;
        const std::size_t left_count =
            place_sides(tris, begin, end, goes_left, out, left, right,
                        [&](const Triangle& t, bool to_left) { sides.add(t, to_left); });
        const std::array<NodeBounds, 2> bounds = sides.finish();
        return SideSplit{left_count, bounds[0], bounds[1]};
    };
    const std::size_t chunks = triangle_chunks(n);
    if (chunks <= 1) return place(0, n, 0, n);

    // Each chunk's count of left ones first, so that every chunk knows where its triangles go.
    std::vector<std::size_t> left_before(chunks + 1, 0);
    parallel_for_index(
        chunks,
        [&](std::size_t c) {
            const TriangleChunk chunk = triangle_chunk(c, n);
            std::size_t left = 0;
            for (std::size_t i = chunk.begin; i < chunk.end; ++i)
                left += goes_left(tris[i]) ? 1 : 0;
            left_before[c + 1] = left;
        },
        1);
    for (std::size_t c = 0; c < chunks; ++c) left_before[c + 1] += left_before[c];
    std::vector<SideSplit> parts(chunks);
    parallel_for_index(
        chunks,
        [&](std::size_t c) {
            const TriangleChunk chunk = triangle_chunk(c, n);
            const std::size_t right_before = chunk.begin - left_before[c];
            parts[c] = place(chunk.begin, chunk.end, left_before[c], n - right_before);
        },
        1);
    SideSplit split{left_before[chunks], {}, {}};
    for (const SideSplit& part : parts) {
        split.left.extend(part.left);
        split.right.extend(part.right);
    }
    return split;
}

}  // namespace glint
