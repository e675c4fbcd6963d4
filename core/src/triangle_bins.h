#pragma once
// Binning a node's triangles by centroid, for the binned surface-area split (dacrt_split.h):
// the grid of a node's bins, the bins, and the accumulator that fills them. Bins hold
// boxes and counts only, so binning is exact in any order: a large node bins its chunks
// in parallel and merges them, with the same result as one pass.

#include <immintrin.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "glint/aabb.h"
#include "glint/ray.h"
#include "glint/triangle.h"
#include "task_sync.h"

namespace glint {

/// What a node knows of its triangles, in grid steps (triangle_grid.h): their union box, the
/// box of their centroids (centroids scaled by 2, as Triangle::centroid2 gives them), and
/// the largest extent of any one triangle along each axis.
struct NodeBounds {
    Aabb box;
    Aabb centroids;
    /// +inf where not tracked (the bins do not track it; see may_hold_large).
    Vec3 largest{0, 0, 0};

    void extend(const NodeBounds& b) {
        box.extend(b.box);
        centroids.extend(b.centroids);
        largest = max(largest, b.largest);
    }
};

inline constexpr Vec3 kLargestUnknown{kInfinity, kInfinity, kInfinity};

/// The bounds of a run of triangles, one at a time.
inline NodeBounds bounds_of(std::span<const Triangle> triangles) {
    NodeBounds b;
    for (const Triangle& t : triangles) {
        const Aabb box = t.grid_box();
        b.box.extend(box);
        b.centroids.extend(box.lo + box.hi);
        b.largest = max(b.largest, box.extent());
    }
    return b;
}

/// "Large": spans over half the node's box on the box's longest axis.
struct LargeTest {
    int axis;
    float half;

    explicit LargeTest(const NodeBounds& bounds)
        : axis(bounds.box.longest_axis()), half(0.5f * bounds.box.extent()[axis]) {}
    bool operator()(const Triangle& t) const {
        return t.hi_at(axis) - t.lo_at(axis) > half;
    }
};

/// Whether any of a node's triangles may be large, so that looking for them could pay.
inline bool may_hold_large(const NodeBounds& bounds) {
    const LargeTest is_large(bounds);
    return bounds.largest[is_large.axis] > is_large.half;
}

/// Lanes x, y, z of an SSE register of box bounds.
inline Vec3 to_vec3(__m128 v) {
    alignas(16) float f[4];
    _mm_store_ps(f, v);
    return {f[0], f[1], f[2]};
}

/// A triangle's box in steps in SSE registers, lanes x, y, z (lane 3 is not part of it):
/// the 16-bit bounds widened to 32-bit integers and converted, exactly.
struct SseBox {
    __m128 lo, hi;

    explicit SseBox(const Triangle& t) {
        static_assert(offsetof(Triangle, lo) == 0 && offsetof(Triangle, hi) == 6);
        const __m128i bytes = _mm_loadu_si128(reinterpret_cast<const __m128i*>(&t));
        const __m128i zero = _mm_setzero_si128();
        lo = _mm_cvtepi32_ps(_mm_unpacklo_epi16(bytes, zero));
        hi = _mm_cvtepi32_ps(_mm_unpacklo_epi16(_mm_srli_si128(bytes, 6), zero));
    }
};

/// A box and a centroid box in SSE registers (x86-64's baseline; lanes x, y, z, lane 3
/// ignored), extended with minps/maxps: the same a < b ? a : b as Aabb::extend.
struct SseBounds {
    __m128 box_lo, box_hi, centroid_lo, centroid_hi;

    static SseBounds empty() {
        const __m128 inf = _mm_set1_ps(kInfinity), minus_inf = _mm_set1_ps(-kInfinity);
        return {inf, minus_inf, inf, minus_inf};
    }
    /// By one triangle's box (lo, hi) and its centroid times 2.
    void extend(__m128 lo, __m128 hi, __m128 centroid2) {
        box_lo = _mm_min_ps(box_lo, lo);
        box_hi = _mm_max_ps(box_hi, hi);
        centroid_lo = _mm_min_ps(centroid_lo, centroid2);
        centroid_hi = _mm_max_ps(centroid_hi, centroid2);
    }
    void extend(const SseBounds& b) {
        box_lo = _mm_min_ps(box_lo, b.box_lo);
        box_hi = _mm_max_ps(box_hi, b.box_hi);
        centroid_lo = _mm_min_ps(centroid_lo, b.centroid_lo);
        centroid_hi = _mm_max_ps(centroid_hi, b.centroid_hi);
    }
    NodeBounds node_bounds(Vec3 largest) const {
        return {{to_vec3(box_lo), to_vec3(box_hi)},
                {to_vec3(centroid_lo), to_vec3(centroid_hi)},
                largest};
    }
};

inline constexpr int kSplitBins = 16;

/// The bins of a node: kSplitBins equal slices of its centroid box's longest axis.
struct BinGrid {
    int axis;
    float lo, scale;

    /// Only for bounds whose centroid extent on that axis is positive.
    explicit BinGrid(const NodeBounds& bounds)
        : axis(bounds.centroids.longest_axis()),
          lo(bounds.centroids.lo[axis]),
          scale(static_cast<float>(kSplitBins) / (bounds.centroids.hi[axis] - lo)) {}

    int bin_of(const Triangle& t) const {
        const int b = static_cast<int>((t.centroid2(axis) - lo) * scale);
        return b < 0 ? 0 : (b >= kSplitBins ? kSplitBins - 1 : b);
    }
};

/// A node's triangles binned on its grid, and how many are large (LargeTest).
struct NodeBins {
    NodeBounds bounds[kSplitBins];
    std::size_t count[kSplitBins] = {};
    std::size_t large = 0;

    void merge(const NodeBins& other) {
        for (int b = 0; b < kSplitBins; ++b) {
            bounds[b].extend(other.bounds[b]);
            count[b] += other.count[b];
        }
        large += other.large;
    }
};

/// Fills the bins of one node, one triangle at a time, in SSE registers. Neighbouring
/// triangles tend to share a bin, and each one's read-modify-write of that bin would wait
/// for the last; four sets of bins, taken in turn, make those chains shorter.
class BinAccumulator {
public:
    explicit BinAccumulator(const NodeBounds& bounds) : grid_(bounds), is_large_(bounds) {
        for (auto& set : sets_) {
            for (SseBounds& b : set) b = SseBounds::empty();
        }
    }

    void add(const Triangle& t) {
        const SseBox box(t);
        const int b = grid_.bin_of(t);
        const std::size_t set = added_++ % kSets;
        ++counts_[set][b];
        sets_[set][b].extend(box.lo, box.hi, _mm_add_ps(box.lo, box.hi));
        large_ += is_large_(t) ? 1 : 0;
    }

    NodeBins finish() const {
        NodeBins bins;
        bins.large = large_;
        for (int b = 0; b < kSplitBins; ++b) {
            SseBounds merged = sets_[0][b];
            bins.count[b] = counts_[0][b];
            for (std::size_t set = 1; set < kSets; ++set) {
                merged.extend(sets_[set][b]);
                bins.count[b] += counts_[set][b];
            }
            bins.bounds[b] = merged.node_bounds(kLargestUnknown);
        }
        return bins;
    }

private:
    static constexpr std::size_t kSets = 4;

    BinGrid grid_;
    LargeTest is_large_;
    SseBounds sets_[kSets][kSplitBins];
    std::size_t counts_[kSets][kSplitBins] = {};
    std::size_t added_ = 0, large_ = 0;
};

/// Triangles per chunk when a large node is binned, or the root's bounds found, in
/// parallel: a fixed size, so the chunks (and the merge order) never depend on the threads.
inline constexpr std::size_t kParallelTriangleChunk = std::size_t{1} << 15;

inline std::size_t triangle_chunks(std::size_t n) {
    return (n + kParallelTriangleChunk - 1) / kParallelTriangleChunk;
}

/// The index range [begin, end) of chunk c of n triangles.
struct TriangleChunk {
    std::size_t begin, end;
};
inline TriangleChunk triangle_chunk(std::size_t c, std::size_t n) {
    return {c * kParallelTriangleChunk, std::min(n, (c + 1) * kParallelTriangleChunk)};
}

/// A node's bins, and when it was binned in several chunks each chunk's own (a parallel
/// partition places each chunk's triangles from its counts).
struct ChunkedBins {
    NodeBins total;
    std::vector<NodeBins> chunks;  // empty for a node of one chunk
};

/// The bins of `tris` on the grid of `bounds`, in parallel chunks when there are many.
inline ChunkedBins bin_triangles(std::span<const Triangle> tris, const NodeBounds& bounds) {
    const std::size_t chunks = triangle_chunks(tris.size());
    const auto bin_chunk = [&](std::size_t c) {
        BinAccumulator bins(bounds);
        const TriangleChunk chunk = triangle_chunk(c, tris.size());
        for (std::size_t i = chunk.begin; i < chunk.end; ++i) bins.add(tris[i]);
        return bins.finish();
    };
    ChunkedBins result;
    if (chunks <= 1) {
        result.total = bin_chunk(0);
        return result;
    }
    result.chunks.resize(chunks);
    parallel_for_index(
        chunks, [&](std::size_t c) { result.chunks[c] = bin_chunk(c); }, 1);
    result.total = result.chunks[0];
    for (std::size_t c = 1; c < chunks; ++c) result.total.merge(result.chunks[c]);
    return result;
}

}  // namespace glint
