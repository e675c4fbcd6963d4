#pragma once
// Eight lanes of AVX2 (no FMA). Include only inside a region compiled for avx2.

#include <immintrin.h>

#include <cstddef>
#include <cstdint>

namespace glint::simd {

struct VFloat8 {
    static constexpr int kWidth = 8;
    struct Mask {
        __m256 m;
    };
    __m256 v;

    static VFloat8 load(const float* p) { return {_mm256_loadu_ps(p)}; }
    static VFloat8 broadcast(float f) { return {_mm256_set1_ps(f)}; }
    /// Lane i: lanes[i][offset], from eight loads: vgatherdps was slower on the rays'
    /// records here (AMD Zen 5).
    static VFloat8 gather(const float* const* lanes, std::size_t offset) {
        const auto at = [&](int i) { return lanes[i][offset]; };
        return {_mm256_setr_ps(at(0), at(1), at(2), at(3), at(4), at(5), at(6), at(7))};
    }
    void store(float* p) const { _mm256_storeu_ps(p, v); }
    static unsigned bits(Mask m) { return static_cast<unsigned>(_mm256_movemask_ps(m.m)); }
};

// Free functions rather than friends: GCC applies #pragma GCC target to them.
inline VFloat8 operator+(VFloat8 a, VFloat8 b) { return {_mm256_add_ps(a.v, b.v)}; }
inline VFloat8 operator-(VFloat8 a, VFloat8 b) { return {_mm256_sub_ps(a.v, b.v)}; }
inline VFloat8 operator*(VFloat8 a, VFloat8 b) { return {_mm256_mul_ps(a.v, b.v)}; }
inline VFloat8 operator/(VFloat8 a, VFloat8 b) { return {_mm256_div_ps(a.v, b.v)}; }
inline VFloat8 operator-(VFloat8 a) { return {_mm256_xor_ps(a.v, _mm256_set1_ps(-0.0f))}; }
inline VFloat8 flip_sign(VFloat8 a, VFloat8 sign) {
    return {_mm256_xor_ps(a.v, _mm256_and_ps(sign.v, _mm256_set1_ps(-0.0f)))};
}
// _OQ: ordered, quiet: false when either side is NaN, as in scalar code.
inline VFloat8::Mask operator>(VFloat8 a, VFloat8 b) { return {_mm256_cmp_ps(a.v, b.v, _CMP_GT_OQ)}; }
inline VFloat8::Mask operator>=(VFloat8 a, VFloat8 b) { return {_mm256_cmp_ps(a.v, b.v, _CMP_GE_OQ)}; }
inline VFloat8::Mask operator<=(VFloat8 a, VFloat8 b) { return {_mm256_cmp_ps(a.v, b.v, _CMP_LE_OQ)}; }
inline VFloat8::Mask operator<(VFloat8 a, VFloat8 b) { return {_mm256_cmp_ps(a.v, b.v, _CMP_LT_OQ)}; }

// _OQ: ordered, quiet, as above (NaN == NaN is false).
inline VFloat8::Mask operator==(VFloat8 a, VFloat8 b) { return {_mm256_cmp_ps(a.v, b.v, _CMP_EQ_OQ)}; }
inline VFloat8::Mask mask_or(VFloat8::Mask a, VFloat8::Mask b) { return {_mm256_or_ps(a.m, b.m)}; }
/// a where m is set, else b.
inline VFloat8 select(VFloat8::Mask m, VFloat8 a, VFloat8 b) { return {_mm256_blendv_ps(b.v, a.v, m.m)}; }
/// Lanes holding the bits of uint32 ids: a < b as unsigned integers (signed compare after
/// flipping the top bit).
inline VFloat8::Mask id_less(VFloat8 a, VFloat8 b) {
    const __m256i top = _mm256_set1_epi32(INT32_MIN);
    const __m256i ua = _mm256_xor_si256(_mm256_castps_si256(a.v), top);
    const __m256i ub = _mm256_xor_si256(_mm256_castps_si256(b.v), top);
    return {_mm256_castsi256_ps(_mm256_cmpgt_epi32(ub, ua))};
}

// a < b ? a : b and a > b ? a : b per lane (minps and maxps pick b when either is NaN).
inline VFloat8 min(VFloat8 a, VFloat8 b) { return {_mm256_min_ps(a.v, b.v)}; }
inline VFloat8 max(VFloat8 a, VFloat8 b) { return {_mm256_max_ps(a.v, b.v)}; }
inline VFloat8 abs(VFloat8 a) { return {_mm256_andnot_ps(_mm256_set1_ps(-0.0f), a.v)}; }

// For each 8-bit lane mask, the lane permutation that packs those lanes to the front.
struct CompressTable8 {
    alignas(32) std::int32_t lanes[256][8] = {};
    constexpr CompressTable8() {
        for (int m = 0; m < 256; ++m) {
            int out = 0;
            for (int lane = 0; lane < 8; ++lane) {
                if (m & (1 << lane)) lanes[m][out++] = lane;
            }
        }
    }
};
inline constexpr CompressTable8 kCompressTable8{};

/// The lanes set in `lanes`, packed to the front (the other lanes: unspecified).
inline VFloat8 compress(unsigned lanes, VFloat8 a) {
    const __m256i order = _mm256_load_si256(reinterpret_cast<const __m256i*>(kCompressTable8.lanes[lanes]));
    return {_mm256_permutevar8x32_ps(a.v, order)};
}

inline VFloat8::Mask mask_and(VFloat8::Mask a, VFloat8::Mask b) { return {_mm256_and_ps(a.m, b.m)}; }

}  // namespace glint::simd
