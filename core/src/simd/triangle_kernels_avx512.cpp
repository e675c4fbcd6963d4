// The passes over a node's triangles (TriangleKernels, plane_split.h) in AVX-512, four
// triangles to a register: the midpoint split's counting and placing, large-triangle
// isolation's scan, and bounds. A Triangle is 16 bytes, one 128-bit lane: lo in its 16-bit
// lanes 0-2, hi in 3-5, the id in 6-7. Shifting each lane right by 6 bytes lines hi up with
// lo, so one add gives lo + hi (centroid2, which fits 16 bits: triangle_grid.h) and one
// subtract the extent, on every axis of four triangles.
//
// The sides mostly come in runs (plane_split.h), and large triangles are few, so most groups
// of four go one way: such a group is stored whole and extends one side's bounds, unmasked.
// A mixed group compresses each side in a register and stores it with a mask (AMD's Zen 4
// and 5 run a compressing store to memory in microcode, many times slower). The right
// side's triangles are reversed first, so that, as in place_sides, it is written from the
// end down in order. A large node, which takes its order from the scene's rather than from
// splits above it, may change sides every few triangles (the full dragon's first split,
// every 12), and a branch a group then mispredicts often: its triangles go in blocks of
// four groups, with one branch a block. A block whose sixteen go one way is stored whole;
// in any other, each group's two sides are packed by a permute, the left ones to the
// bottom of a register, the right ones reversed to its top, and each register is stored
// whole. The slots such a store writes past its side's triangles are the call's own
// (TriangleKernels::place) and are filled by later stores; where too few of those remain,
// a block goes a group at a time. On the full dragon's first split that took 0.6 instead
// of 1.5 ms (docs/tracer.md, "The triangle kernels"). Bounds are 16-bit minima and maxima,
// converted to floats at the end: the same values as the one-at-a-time pass, whose floats
// hold the same integers. The output is therefore the baseline's, bit for bit.
//
// Everything defined between the pragmas is compiled for AVX-512 F and BW and BMI2; the
// shared headers come first (see kernels_avx512.cpp).

#include <immintrin.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <span>

#include "kernels.h"
#include "plane_split.h"

#pragma GCC push_options
#pragma GCC target("avx512f,avx512bw,bmi2,popcnt")
// GCC 12's AVX-512 headers trip their own -W(maybe-)uninitialized (GCC bug 105593).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"

namespace glint::simd {

namespace {

// For the four bits of a group's triangles: the mask of their 64-bit halves, of their
// 16-bit lanes, and the bits of the group reversed.
struct GroupMasks {
    std::array<std::uint8_t, 16> qwords{};
    std::array<std::uint32_t, 16> words{};
    std::array<std::uint8_t, 16> reversed{};

    constexpr GroupMasks() {
        for (unsigned m = 0; m < 16; ++m) {
            for (unsigned k = 0; k < 4; ++k) {
                if (((m >> k) & 1) == 0) continue;
                qwords[m] = static_cast<std::uint8_t>(qwords[m] | (3u << (2 * k)));
                words[m] |= 0xFFu << (8 * k);
                reversed[m] = static_cast<std::uint8_t>(reversed[m] | (1u << (3 - k)));
            }
        }
    }
};
constexpr GroupMasks kMasks;

// The group's four triangles in reverse order.
__m512i reversed(__m512i v) { return _mm512_shuffle_i64x2(v, v, _MM_SHUFFLE(0, 1, 2, 3)); }

// For the four bits of a group's triangles, the 64-bit lanes that pack them for a whole
// store: `low` puts those triangles at the bottom of the register, in order; `high` puts
// them at its top, reversed (the last of them in the lowest of those slots). The other lanes
// repeat triangle 0, whatever it is: they land in slots that later stores fill.
struct PackTables {
    alignas(64) std::array<std::array<std::int64_t, 8>, 16> low{}, high{};

    constexpr PackTables() {
        for (unsigned m = 0; m < 16; ++m) {
            std::size_t low_slot = 0, high_slot = 3;
            for (unsigned k = 0; k < 4; ++k) {
                if (((m >> k) & 1) == 0) continue;
                low[m][2 * low_slot] = 2 * k;
                low[m][2 * low_slot + 1] = 2 * k + 1;
                ++low_slot;
                high[m][2 * high_slot] = 2 * k;
                high[m][2 * high_slot + 1] = 2 * k + 1;
                --high_slot;
            }
        }
    }
};
constexpr PackTables kPack;

// A group of four triangles and what every pass needs of it, in 16-bit lanes 0-2 of each
// 128-bit lane: lo + hi (centroid2) and hi - lo (the extent).
struct Group {
    __m512i v, centroid2, extent;

    explicit Group(__m512i triangles) : v(triangles) {
        const __m512i hi = _mm512_bsrli_epi128(v, 6);
        centroid2 = _mm512_add_epi16(v, hi);
        extent = _mm512_sub_epi16(hi, v);
    }
};

// Calls f(group, valid, first) for the groups of four of `tris` in order: `valid` has a bit
// for each of the group's triangles (all four but in the last group), `first` is the index of
// its first triangle. The last group's missing triangles are zero.
template <typename F>
void for_each_group(std::span<const Triangle> tris, const F& f) {
    const std::size_t n = tris.size(), whole = n / 4 * 4;
    for (std::size_t i = 0; i < whole; i += 4)
        f(Group(_mm512_loadu_si512(tris.data() + i)), 15u, i);
    if (whole < n) {
        const unsigned valid = (1u << (n - whole)) - 1;
        f(Group(_mm512_maskz_loadu_epi64(kMasks.qwords[valid], tris.data() + whole)), valid, whole);
    }
}

// What every group of a pass needs of the plane.
struct Plane {
    __mmask32 axis_words;  // lane `axis` of each triangle
    __m512i threshold;

    explicit Plane(const SplitPlane& plane)
        : axis_words(0x01010101u << plane.axis()),
          // centroid2 <= 2 kSteps < 65535: a threshold clamped to 65535 decides the same.
          threshold(_mm512_set1_epi16(static_cast<short>(
              static_cast<std::uint16_t>(std::min<std::uint32_t>(plane.threshold(), 65535))))) {}

    // The bits of the triangles whose centroid2 is below the threshold.
    unsigned left_of(__m512i centroid2) const {
        return _pext_u32(_mm512_mask_cmplt_epu16_mask(axis_words, centroid2, threshold),
                         axis_words);
    }
};

// One side's bounds: lanes 0-2 of each 128-bit lane hold the minima of lo and centroid2 and
// the maxima of centroid2 and the extent; lanes 3-5 of hi_max hold the maxima of hi.
struct Side {
    __m512i lo_min, hi_max, centroid_min, centroid_max, extent_max;
    std::size_t count = 0;

    // Written out: GCC 12 compiles an implicit constructor without the target pragma.
    Side()
        : lo_min(_mm512_set1_epi16(-1)),
          hi_max(_mm512_setzero_si512()),
          centroid_min(_mm512_set1_epi16(-1)),
          centroid_max(_mm512_setzero_si512()),
          extent_max(_mm512_setzero_si512()) {}

    void add_all(const Group& g) {
        lo_min = _mm512_min_epu16(lo_min, g.v);
        hi_max = _mm512_max_epu16(hi_max, g.v);
        centroid_min = _mm512_min_epu16(centroid_min, g.centroid2);
        centroid_max = _mm512_max_epu16(centroid_max, g.centroid2);
        extent_max = _mm512_max_epu16(extent_max, g.extent);
        count += 4;
    }
    // The triangles of `which` (bits) only.
    void add(const Group& g, unsigned which) {
        const __mmask32 m = kMasks.words[which];
        lo_min = _mm512_mask_min_epu16(lo_min, m, lo_min, g.v);
        hi_max = _mm512_mask_max_epu16(hi_max, m, hi_max, g.v);
        centroid_min = _mm512_mask_min_epu16(centroid_min, m, centroid_min, g.centroid2);
        centroid_max = _mm512_mask_max_epu16(centroid_max, m, centroid_max, g.centroid2);
        extent_max = _mm512_mask_max_epu16(extent_max, m, extent_max, g.extent);
        count += static_cast<std::size_t>(std::popcount(which));
    }

    static __m128i min4(__m512i x) {
        const __m256i a =
            _mm256_min_epu16(_mm512_castsi512_si256(x), _mm512_extracti64x4_epi64(x, 1));
        return _mm_min_epu16(_mm256_castsi256_si128(a), _mm256_extracti128_si256(a, 1));
    }
    static __m128i max4(__m512i x) {
        const __m256i a =
            _mm256_max_epu16(_mm512_castsi512_si256(x), _mm512_extracti64x4_epi64(x, 1));
        return _mm_max_epu16(_mm256_castsi256_si128(a), _mm256_extracti128_si256(a, 1));
    }

    NodeBounds finish() const {
        if (count == 0) return {};  // as SideAccumulator leaves an empty side
        alignas(16) std::uint16_t lo[8], hi[8], c_lo[8], c_hi[8], extent[8];
        _mm_store_si128(reinterpret_cast<__m128i*>(lo), min4(lo_min));
        _mm_store_si128(reinterpret_cast<__m128i*>(hi), max4(hi_max));
        _mm_store_si128(reinterpret_cast<__m128i*>(c_lo), min4(centroid_min));
        _mm_store_si128(reinterpret_cast<__m128i*>(c_hi), max4(centroid_max));
        _mm_store_si128(reinterpret_cast<__m128i*>(extent), max4(extent_max));
        const auto vec = [](const std::uint16_t* w) {
            return Vec3{float(w[0]), float(w[1]), float(w[2])};
        };
        return {{vec(lo), vec(hi + 3)}, {vec(c_lo), vec(c_hi)}, vec(extent)};
    }
};

std::size_t count_left_of_plane_avx512(std::span<const Triangle> tris, const SplitPlane& split) {
    const Plane plane(split);
    std::size_t left = 0;
    for_each_group(tris, [&](const Group& g, unsigned valid, std::size_t) {
        left += static_cast<std::size_t>(std::popcount(plane.left_of(g.centroid2) & valid));
    });
    return left;
}

// Where placing writes: the next slot of each side (the left side's grows up from `left`,
// the right side's down from `right`, exclusive), and both sides' bounds.
struct Placing {
    Triangle* out;
    std::size_t left, right;
    Side left_side, right_side;
};

// A group `to_left` of whose `valid` triangles go left, writing only its triangles' slots:
// whole if they all go one way, else with masked stores.
[[gnu::always_inline]] inline void place_group(const Group& g, unsigned to_left,
                                               unsigned valid, Placing& p) {
    const unsigned to_right = valid & ~to_left;
    if (valid == 15 && to_left == 15) {
        p.left_side.add_all(g);
        _mm512_storeu_si512(p.out + p.left, g.v);
        p.left += 4;
        return;
    }
    if (valid == 15 && to_right == 15) {
        p.right_side.add_all(g);
        p.right -= 4;
        _mm512_storeu_si512(p.out + p.right, reversed(g.v));
        return;
    }
    p.left_side.add(g, to_left);
    p.right_side.add(g, to_right);
    const auto left_count = static_cast<unsigned>(std::popcount(to_left));
    const auto right_count = static_cast<unsigned>(std::popcount(to_right));
    _mm512_mask_storeu_epi64(p.out + p.left, kMasks.qwords[(1u << left_count) - 1],
                             _mm512_maskz_compress_epi64(kMasks.qwords[to_left], g.v));
    p.left += left_count;
    p.right -= right_count;
    _mm512_mask_storeu_epi64(
        p.out + p.right, kMasks.qwords[(1u << right_count) - 1],
        _mm512_maskz_compress_epi64(kMasks.qwords[kMasks.reversed[to_right]], reversed(g.v)));
}

// A whole group with whole stores, which write up to three slots past each side's end.
[[gnu::always_inline]] inline void place_group_whole(const Group& g, unsigned to_left,
                                                     Placing& p) {
    const unsigned to_right = 15u & ~to_left;
    p.left_side.add(g, to_left);
    p.right_side.add(g, to_right);
    _mm512_storeu_si512(p.out + p.left, _mm512_permutexvar_epi64(
                                            _mm512_load_si512(kPack.low[to_left].data()), g.v));
    _mm512_storeu_si512(p.out + p.right - 4,
                        _mm512_permutexvar_epi64(
                            _mm512_load_si512(kPack.high[to_right].data()), g.v));
    p.left += static_cast<unsigned>(std::popcount(to_left));
    p.right -= static_cast<unsigned>(std::popcount(to_right));
}

// Nodes of at least this many triangles are placed in blocks of 16 (see the top of the
// file): the sides change most often in large nodes, which take their order from the
// scene's (a mesh's order follows one axis, so a split across it changes sides often)
// rather than from splits above them, which sorted smaller ones into runs. Those are placed
// a group at a time.
constexpr std::size_t kBlocksFrom = std::size_t{1} << 15;

SideSplit place_by_plane_avx512(std::span<const Triangle> tris, const SplitPlane& split,
                                Triangle* out, std::size_t left, std::size_t right,
                                std::size_t left_end, std::size_t right_begin) {
    const Plane plane(split);
    Placing p{out, left, right, Side(), Side()};
    constexpr std::size_t kBlock = 16;  // triangles: four groups
    const std::size_t n = tris.size();
    std::size_t i = 0;
    for (; n >= kBlocksFrom && i + kBlock <= n; i += kBlock) {
        const Group g[4] = {Group(_mm512_loadu_si512(tris.data() + i)),
                            Group(_mm512_loadu_si512(tris.data() + i + 4)),
                            Group(_mm512_loadu_si512(tris.data() + i + 8)),
                            Group(_mm512_loadu_si512(tris.data() + i + 12))};
        unsigned to_left[4], block_left = 0;
        for (unsigned k = 0; k < 4; ++k) {
            to_left[k] = plane.left_of(g[k].centroid2);
            block_left |= to_left[k] << (4 * k);
        }
        if (block_left == 0xFFFFu) {
            for (std::size_t k = 0; k < 4; ++k) {
                p.left_side.add_all(g[k]);
                _mm512_storeu_si512(p.out + p.left + 4 * k, g[k].v);
            }
            p.left += kBlock;
        } else if (block_left == 0) {
            for (std::size_t k = 0; k < 4; ++k) {
                p.right_side.add_all(g[k]);
                _mm512_storeu_si512(p.out + p.right - 4 * (k + 1), reversed(g[k].v));
            }
            p.right -= kBlock;
        } else if (p.left + kBlock <= left_end && right_begin + kBlock <= p.right &&
                   p.right - p.left >= 2 * kBlock) {
            // The block's stores reach at most 16 slots past each side's end, which must be
            // the call's own, and where the sides share the slots between them (one pass
            // over a node), 32 free ones keep what each side writes off the other's.
            for (unsigned k = 0; k < 4; ++k) place_group_whole(g[k], to_left[k], p);
        } else {
            for (unsigned k = 0; k < 4; ++k) place_group(g[k], to_left[k], 15u, p);
        }
    }
    for_each_group(tris.subspan(i), [&](const Group& g, unsigned valid, std::size_t) {
        place_group(g, plane.left_of(g.centroid2) & valid, valid, p);
    });
    return {p.left_side.count, p.left_side.finish(), p.right_side.finish()};
}

// scan_right by a LargeTest: extent on its axis above `half`. The extent is a whole number
// of steps, so above half means above floor(half).
void scan_large_avx512(std::span<const Triangle> tris, std::size_t first, const LargeTest& is_large,
                       std::size_t max_right, RightScan& out) {
    const __mmask32 axis_words = 0x01010101u << is_large.axis;
    const __m512i floor_half = _mm512_set1_epi16(static_cast<short>(
        static_cast<std::uint16_t>(std::min(std::floor(std::max(is_large.half, 0.0f)), 65535.0f))));
    Side small_side, large_side;
    for_each_group(tris, [&](const Group& g, unsigned valid, std::size_t index) {
        const unsigned large =
            _pext_u32(_mm512_mask_cmpgt_epu16_mask(axis_words, g.extent, floor_half), axis_words) &
            valid;
        if (valid == 15 && large == 0) {
            small_side.add_all(g);
            return;
        }
        small_side.add(g, valid & ~large);
        large_side.add(g, large);
        for (unsigned bits = large; bits != 0; bits &= bits - 1) {
            if (++out.right_count <= max_right) {
                const auto k = static_cast<std::size_t>(std::countr_zero(bits));
                out.right.push_back(first + index + k);
            }
        }
    });
    out.sides = {small_side.count, small_side.finish(), large_side.finish()};
}

NodeBounds bounds_avx512(std::span<const Triangle> tris) {
    Side side;
    for_each_group(tris, [&](const Group& g, unsigned valid, std::size_t) {
        if (valid == 15) {
            side.add_all(g);
        } else {
            side.add(g, valid);
        }
    });
    return side.finish();
}

}  // namespace

TriangleKernels triangle_kernels_avx512() {
    __builtin_cpu_init();
    if (!__builtin_cpu_supports("avx512bw") || !__builtin_cpu_supports("bmi2")) {
        return triangle_kernels_avx2();  // the same results, two triangles at a time
    }
    return {count_left_of_plane_avx512, place_by_plane_avx512, scan_large_avx512, bounds_avx512};
}

}  // namespace glint::simd
#pragma GCC diagnostic pop
#pragma GCC pop_options
