#pragma once
// Four lanes of SSE4.1. Include only inside a region compiled for sse4.1.

#include <immintrin.h>

#include <cstddef>
#include <cstdint>

namespace glint::simd {

struct VFloat4 {
    static constexpr int kWidth = 4;
    struct Mask {
        __m128 m;
    };
    __m128 v;

    static VFloat4 load(const float* p) { return {_mm_loadu_ps(p)}; }
    static VFloat4 broadcast(float f) { return {_mm_set1_ps(f)}; }
    /// Lane i: lanes[i][offset] (SSE has no gather: four loads).
    static VFloat4 gather(const float* const* lanes, std::size_t offset) {
        const auto at = [&](int i) { return lanes[i][offset]; };
        return {_mm_setr_ps(at(0), at(1), at(2), at(3))};
    }
    void store(float* p) const { _mm_storeu_ps(p, v); }
    static unsigned bits(Mask m) { return static_cast<unsigned>(_mm_movemask_ps(m.m)); }
};

// Free functions rather than friends: GCC applies #pragma GCC target to them.
inline VFloat4 operator+(VFloat4 a, VFloat4 b) { return {_mm_add_ps(a.v, b.v)}; }
inline VFloat4 operator-(VFloat4 a, VFloat4 b) { return {_mm_sub_ps(a.v, b.v)}; }
inline VFloat4 operator*(VFloat4 a, VFloat4 b) { return {_mm_mul_ps(a.v, b.v)}; }
inline VFloat4 operator/(VFloat4 a, VFloat4 b) { return {_mm_div_ps(a.v, b.v)}; }
inline VFloat4 operator-(VFloat4 a) { return {_mm_xor_ps(a.v, _mm_set1_ps(-0.0f))}; }
inline VFloat4 flip_sign(VFloat4 a, VFloat4 sign) {
    return {_mm_xor_ps(a.v, _mm_and_ps(sign.v, _mm_set1_ps(-0.0f)))};
}
// Ordered comparisons: false when either side is NaN, as in scalar code.
inline VFloat4::Mask operator>(VFloat4 a, VFloat4 b) { return {_mm_cmpgt_ps(a.v, b.v)}; }
inline VFloat4::Mask operator>=(VFloat4 a, VFloat4 b) { return {_mm_cmpge_ps(a.v, b.v)}; }
inline VFloat4::Mask operator<=(VFloat4 a, VFloat4 b) { return {_mm_cmple_ps(a.v, b.v)}; }
inline VFloat4::Mask operator<(VFloat4 a, VFloat4 b) { return {_mm_cmplt_ps(a.v, b.v)}; }

inline VFloat4::Mask operator==(VFloat4 a, VFloat4 b) { return {_mm_cmpeq_ps(a.v, b.v)}; }
inline VFloat4::Mask mask_or(VFloat4::Mask a, VFloat4::Mask b) { return {_mm_or_ps(a.m, b.m)}; }
/// a where m is set, else b.
inline VFloat4 select(VFloat4::Mask m, VFloat4 a, VFloat4 b) { return {_mm_blendv_ps(b.v, a.v, m.m)}; }
/// Lanes holding the bits of uint32 ids: a < b as unsigned integers (signed compare after
/// flipping the top bit).
inline VFloat4::Mask id_less(VFloat4 a, VFloat4 b) {
    const __m128i top = _mm_set1_epi32(INT32_MIN);
    const __m128i ua = _mm_xor_si128(_mm_castps_si128(a.v), top);
    const __m128i ub = _mm_xor_si128(_mm_castps_si128(b.v), top);
    return {_mm_castsi128_ps(_mm_cmplt_epi32(ua, ub))};
}

// a < b ? a : b and a > b ? a : b per lane (minps and maxps pick b when either is NaN).
inline VFloat4 min(VFloat4 a, VFloat4 b) { return {_mm_min_ps(a.v, b.v)}; }
inline VFloat4 max(VFloat4 a, VFloat4 b) { return {_mm_max_ps(a.v, b.v)}; }
inline VFloat4 abs(VFloat4 a) { return {_mm_andnot_ps(_mm_set1_ps(-0.0f), a.v)}; }

// For each 4-bit lane mask, the byte shuffle that packs those lanes to the front.
struct CompressTable4 {
    alignas(16) std::uint8_t bytes[16][16] = {};
    constexpr CompressTable4() {
        for (int m = 0; m < 16; ++m) {
            int out = 0;
            for (int lane = 0; lane < 4; ++lane) {
                if (!(m & (1 << lane))) continue;
                for (int b = 0; b < 4; ++b) bytes[m][4 * out + b] = static_cast<std::uint8_t>(4 * lane + b);
                ++out;
            }
        }
    }
};
inline constexpr CompressTable4 kCompressTable4{};

/// The lanes set in `lanes`, packed to the front (the other lanes: unspecified).
inline VFloat4 compress(unsigned lanes, VFloat4 a) {
    const __m128i shuffle = _mm_load_si128(reinterpret_cast<const __m128i*>(kCompressTable4.bytes[lanes]));
    return {_mm_castsi128_ps(_mm_shuffle_epi8(_mm_castps_si128(a.v), shuffle))};
}

inline VFloat4::Mask mask_and(VFloat4::Mask a, VFloat4::Mask b) { return {_mm_and_ps(a.m, b.m)}; }

}  // namespace glint::simd
