// The passes over a node's triangles (TriangleKernels, plane_split.h) in AVX2, two
// triangles to a register, for CPUs without AVX-512 BW. The layout and the arithmetic are
// those of triangle_kernels_avx512.cpp: a Triangle is one 128-bit lane, shifting it right by
// 6 bytes lines hi up with lo, and bounds are 16-bit minima and maxima, converted to floats
// at the end, so the results are the baseline's, bit for bit. What AVX2 lacks:
//  - unsigned 16-bit compares: centroid2 (at most 2 kSteps = 65534) is compared with its
//    top bit flipped, as a signed number; an extent (at most kSteps) fits a signed one;
//  - masks per lane: a compare's bytes give each triangle's bit (movemask), and a side
//    adds one triangle of a pair by setting the other's lanes to the identity (all ones for
//    a minimum, zero for a maximum) with an or or an and;
//  - compressing stores: a pair whose triangles go to different sides stores each 128-bit
//    half on its own.
// Neither pext (microcoded on AMD's Zen 1 and 2) nor gathers are used.
//
// Everything defined between the pragmas is compiled for AVX2; the shared headers come
// first (see kernels_avx2.cpp).

#include <immintrin.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <span>

#include "kernels.h"
#include "plane_split.h"

#pragma GCC push_options
#pragma GCC target("avx2,popcnt")

namespace glint::simd {

namespace {

// A pair of triangles and what every pass needs of it, in 16-bit lanes 0-2 of each 128-bit
// lane: lo + hi (centroid2) and hi - lo (the extent).
struct Pair {
    __m256i v, centroid2, extent;

    explicit Pair(__m256i triangles) : v(triangles) {
        const __m256i hi = _mm256_bsrli_epi128(v, 6);
        centroid2 = _mm256_add_epi16(v, hi);
        extent = _mm256_sub_epi16(hi, v);
    }
};

// Which triangles of a pair a compare holds for, from 16-bit lane `axis` of each 128-bit
// lane: of() gives the compare's bytes at the low byte of those lanes, one bit a triangle
// (both or none set: the pair goes one way), bits() turns them into bit 0 for the low half
// and bit 1 for the high one.
class AxisBits {
public:
    explicit AxisBits(int axis)
        : shift_(2 * static_cast<unsigned>(axis)), both_((1u << shift_) | (1u << (shift_ + 16))) {}

    unsigned of(__m256i compare) const {
        return static_cast<unsigned>(_mm256_movemask_epi8(compare)) & both_;
    }
    unsigned both() const { return both_; }
    unsigned bits(unsigned bytes) const {
        return ((bytes >> shift_) & 1u) | ((bytes >> (shift_ + 15)) & 2u);
    }

private:
    unsigned shift_, both_;
};

// Calls f(pair, valid, first) for the pairs of `tris` in order: `valid` has a bit for each
// of the pair's triangles (both but in a last pair of one), `first` is the index of its first
// triangle. A last pair's missing triangle is zero.
template <typename F>
void for_each_pair(std::span<const Triangle> tris, const F& f) {
    const std::size_t n = tris.size(), whole = n / 2 * 2;
    for (std::size_t i = 0; i < whole; i += 2) {
        f(Pair(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(tris.data() + i))), 3u, i);
    }
    if (whole < n) {
        const __m128i last = _mm_loadu_si128(reinterpret_cast<const __m128i*>(tris.data() + whole));
        f(Pair(_mm256_set_m128i(_mm_setzero_si128(), last)), 1u, whole);
    }
}

// What every pair of a pass needs of the plane.
struct Plane {
    AxisBits axis;
    __m256i threshold;  // with its top bit flipped, as the centroids will be

    explicit Plane(const SplitPlane& plane)
        : axis(plane.axis()),
          // centroid2 <= 2 kSteps < 65535: a threshold clamped to 65535 decides the same.
          threshold(_mm256_set1_epi16(static_cast<short>(
              static_cast<std::uint16_t>(std::min<std::uint32_t>(plane.threshold(), 65535)) ^
              0x8000u))) {}

    // The AxisBits bytes of the triangles whose centroid2 is below the threshold.
    unsigned left_of(__m256i centroid2) const {
        const __m256i flipped = _mm256_xor_si256(centroid2, _mm256_set1_epi16(-0x8000));
        return axis.of(_mm256_cmpgt_epi16(threshold, flipped));
    }
};

// For the two bits of a pair's triangles: all ones in the 128-bit halves they set.
struct PairMasks {
    __m256i halves[4];  // not std::array: GCC drops a vector type's attributes there
    PairMasks()
        : halves{_mm256_setzero_si256(), _mm256_set_epi64x(0, 0, -1, -1),
                 _mm256_set_epi64x(-1, -1, 0, 0), _mm256_set1_epi64x(-1)} {}
};

// One side's bounds: lanes 0-2 of each 128-bit lane hold the minima of lo and centroid2 and
// the maxima of centroid2 and the extent; lanes 3-5 of hi_max hold the maxima of hi.
struct Side {
    __m256i lo_min, hi_max, centroid_min, centroid_max, extent_max;
    std::size_t count = 0;

    // Written out: GCC 12 compiles an implicit constructor without the target pragma.
    Side()
        : lo_min(_mm256_set1_epi16(-1)),
          hi_max(_mm256_setzero_si256()),
          centroid_min(_mm256_set1_epi16(-1)),
          centroid_max(_mm256_setzero_si256()),
          extent_max(_mm256_setzero_si256()) {}

    void add_all(const Pair& p) {
        lo_min = _mm256_min_epu16(lo_min, p.v);
        hi_max = _mm256_max_epu16(hi_max, p.v);
        centroid_min = _mm256_min_epu16(centroid_min, p.centroid2);
        centroid_max = _mm256_max_epu16(centroid_max, p.centroid2);
        extent_max = _mm256_max_epu16(extent_max, p.extent);
        count += 2;
    }
    // The triangles of `which` (bits) only: the others' lanes become the identity.
    void add(const Pair& p, unsigned which, const PairMasks& masks) {
        const __m256i keep = masks.halves[which];
        const __m256i ones = _mm256_set1_epi16(-1);
        const __m256i drop = _mm256_xor_si256(keep, ones);
        const auto for_min = [&](__m256i x) { return _mm256_or_si256(x, drop); };
        const auto for_max = [&](__m256i x) { return _mm256_and_si256(x, keep); };
        lo_min = _mm256_min_epu16(lo_min, for_min(p.v));
        hi_max = _mm256_max_epu16(hi_max, for_max(p.v));
        centroid_min = _mm256_min_epu16(centroid_min, for_min(p.centroid2));
        centroid_max = _mm256_max_epu16(centroid_max, for_max(p.centroid2));
        extent_max = _mm256_max_epu16(extent_max, for_max(p.extent));
        count += static_cast<std::size_t>(std::popcount(which));
    }

    static __m128i min2(__m256i x) {
        return _mm_min_epu16(_mm256_castsi256_si128(x), _mm256_extracti128_si256(x, 1));
    }
    static __m128i max2(__m256i x) {
        return _mm_max_epu16(_mm256_castsi256_si128(x), _mm256_extracti128_si256(x, 1));
    }

    NodeBounds finish() const {
        if (count == 0) return {};  // as SideAccumulator leaves an empty side
        alignas(16) std::uint16_t lo[8], hi[8], c_lo[8], c_hi[8], extent[8];
        _mm_store_si128(reinterpret_cast<__m128i*>(lo), min2(lo_min));
        _mm_store_si128(reinterpret_cast<__m128i*>(hi), max2(hi_max));
        _mm_store_si128(reinterpret_cast<__m128i*>(c_lo), min2(centroid_min));
        _mm_store_si128(reinterpret_cast<__m128i*>(c_hi), max2(centroid_max));
        _mm_store_si128(reinterpret_cast<__m128i*>(extent), max2(extent_max));
        const auto vec = [](const std::uint16_t* w) {
            return Vec3{float(w[0]), float(w[1]), float(w[2])};
        };
        return {{vec(lo), vec(hi + 3)}, {vec(c_lo), vec(c_hi)}, vec(extent)};
    }
};

void store_triangle(Triangle* at, __m128i t) {
    _mm_storeu_si128(reinterpret_cast<__m128i*>(at), t);
}

std::size_t count_left_of_plane_avx2(std::span<const Triangle> tris, const SplitPlane& split) {
    const Plane plane(split);
    std::size_t left = 0;
    for_each_pair(tris, [&](const Pair& p, unsigned valid, std::size_t) {
        const unsigned bytes = plane.left_of(p.centroid2);
        left += static_cast<std::size_t>(
            std::popcount(valid == 3 ? bytes : plane.axis.bits(bytes) & valid));
    });
    return left;
}

SideSplit place_by_plane_avx2(std::span<const Triangle> tris, const SplitPlane& split,
                              Triangle* out, std::size_t left, std::size_t right,
                              std::size_t /*left_end*/, std::size_t /*right_begin*/) {
    const Plane plane(split);
    const PairMasks masks;
    Side left_side, right_side;
    for_each_pair(tris, [&](const Pair& p, unsigned valid, std::size_t) {
        const unsigned left_bytes = plane.left_of(p.centroid2);
        if (valid == 3 && left_bytes == plane.axis.both()) {
            left_side.add_all(p);
            _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + left), p.v);
            left += 2;
            return;
        }
        if (valid == 3 && left_bytes == 0) {
            right_side.add_all(p);
            right -= 2;
            // From the end down, in order: the pair swapped.
            _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + right),
                                _mm256_permute2x128_si256(p.v, p.v, 1));
            return;
        }
        // One each way, or a last pair's one triangle.
        const unsigned to_left = plane.axis.bits(left_bytes) & valid;
        const unsigned to_right = valid & ~to_left;
        left_side.add(p, to_left, masks);
        right_side.add(p, to_right, masks);
        const __m128i low = _mm256_castsi256_si128(p.v);
        const __m128i high = _mm256_extracti128_si256(p.v, 1);
        if (to_left != 0) store_triangle(out + left++, to_left == 1 ? low : high);
        if (to_right != 0) store_triangle(out + --right, to_right == 1 ? low : high);
    });
    return {left_side.count, left_side.finish(), right_side.finish()};
}

// scan_right by a LargeTest: extent on its axis above `half`. The extent is a whole number
// of steps, so above half means above floor(half); at most kSteps, so the compare may be
// signed.
void scan_large_avx2(std::span<const Triangle> tris, std::size_t first, const LargeTest& is_large,
                     std::size_t max_right, RightScan& out) {
    const __m256i floor_half = _mm256_set1_epi16(static_cast<short>(
        std::min(std::floor(std::max(is_large.half, 0.0f)), TriangleGrid::kSteps)));
    const AxisBits axis(is_large.axis);
    const PairMasks masks;
    Side small_side, large_side;
    for_each_pair(tris, [&](const Pair& p, unsigned valid, std::size_t index) {
        const unsigned large_bytes = axis.of(_mm256_cmpgt_epi16(p.extent, floor_half));
        if (valid == 3 && large_bytes == 0) {
            small_side.add_all(p);
            return;
        }
        const unsigned large = axis.bits(large_bytes) & valid;
        small_side.add(p, valid & ~large, masks);
        large_side.add(p, large, masks);
        for (unsigned bits = large; bits != 0; bits &= bits - 1) {
            if (++out.right_count <= max_right) {
                const auto k = static_cast<std::size_t>(std::countr_zero(bits));
                out.right.push_back(first + index + k);
            }
        }
    });
    out.sides = {small_side.count, small_side.finish(), large_side.finish()};
}

NodeBounds bounds_avx2(std::span<const Triangle> tris) {
    const PairMasks masks;
    Side side;
    for_each_pair(tris, [&](const Pair& p, unsigned valid, std::size_t) {
        if (valid == 3) {
            side.add_all(p);
        } else {
            side.add(p, valid, masks);
        }
    });
    return side.finish();
}

}  // namespace

TriangleKernels triangle_kernels_avx2() {
    return {count_left_of_plane_avx2, place_by_plane_avx2, scan_large_avx2, bounds_avx2};
}

}  // namespace glint::simd
#pragma GCC pop_options
