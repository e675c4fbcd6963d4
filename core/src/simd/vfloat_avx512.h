#pragma once
// Sixteen lanes of AVX-512F, with mask registers. Include only inside a region compiled
// for avx512f. (Float xor/and are AVX-512DQ, so sign bits go through the integer forms.)

#include <immintrin.h>

#include <cstddef>

namespace glint::simd {

struct VFloat16 {
    static constexpr int kWidth = 16;
    struct Mask {
        __mmask16 m;
    };
    __m512 v;

    static VFloat16 load(const float* p) { return {_mm512_loadu_ps(p)}; }
    static VFloat16 broadcast(float f) { return {_mm512_set1_ps(f)}; }
    /// Lane i: lanes[i][offset], from sixteen loads: vgatherdps was slower on the rays'
    /// records here (AMD Zen 5).
    static VFloat16 gather(const float* const* lanes, std::size_t offset) {
        const auto at = [&](int i) { return lanes[i][offset]; };
        return {_mm512_setr_ps(at(0), at(1), at(2), at(3), at(4), at(5), at(6), at(7), at(8), at(9),
                               at(10), at(11), at(12), at(13), at(14), at(15))};
    }
    void store(float* p) const { _mm512_storeu_ps(p, v); }
    static unsigned bits(Mask m) { return static_cast<unsigned>(m.m); }
};

// Free functions rather than friends: GCC applies #pragma GCC target to them.
inline VFloat16 operator+(VFloat16 a, VFloat16 b) { return {_mm512_add_ps(a.v, b.v)}; }
inline VFloat16 operator-(VFloat16 a, VFloat16 b) { return {_mm512_sub_ps(a.v, b.v)}; }
inline VFloat16 operator*(VFloat16 a, VFloat16 b) { return {_mm512_mul_ps(a.v, b.v)}; }
inline VFloat16 operator/(VFloat16 a, VFloat16 b) { return {_mm512_div_ps(a.v, b.v)}; }
inline VFloat16 operator-(VFloat16 a) {
    return {_mm512_castsi512_ps(_mm512_xor_si512(_mm512_castps_si512(a.v), _mm512_set1_epi32(INT32_MIN)))};
}
inline VFloat16 flip_sign(VFloat16 a, VFloat16 sign) {
    const __m512i s = _mm512_and_si512(_mm512_castps_si512(sign.v), _mm512_set1_epi32(INT32_MIN));
    return {_mm512_castsi512_ps(_mm512_xor_si512(_mm512_castps_si512(a.v), s))};
}
// _OQ: ordered, quiet: false when either side is NaN, as in scalar code.
inline VFloat16::Mask operator>(VFloat16 a, VFloat16 b) { return {_mm512_cmp_ps_mask(a.v, b.v, _CMP_GT_OQ)}; }
inline VFloat16::Mask operator>=(VFloat16 a, VFloat16 b) { return {_mm512_cmp_ps_mask(a.v, b.v, _CMP_GE_OQ)}; }
inline VFloat16::Mask operator<=(VFloat16 a, VFloat16 b) { return {_mm512_cmp_ps_mask(a.v, b.v, _CMP_LE_OQ)}; }
inline VFloat16::Mask operator<(VFloat16 a, VFloat16 b) { return {_mm512_cmp_ps_mask(a.v, b.v, _CMP_LT_OQ)}; }

inline VFloat16::Mask operator==(VFloat16 a, VFloat16 b) { return {_mm512_cmp_ps_mask(a.v, b.v, _CMP_EQ_OQ)}; }
inline VFloat16::Mask mask_or(VFloat16::Mask a, VFloat16::Mask b) {
    return {static_cast<__mmask16>(a.m | b.m)};
}
/// a where m is set, else b.
inline VFloat16 select(VFloat16::Mask m, VFloat16 a, VFloat16 b) {
    return {_mm512_mask_blend_ps(m.m, b.v, a.v)};
}
/// Lanes holding the bits of uint32 ids: a < b as unsigned integers.
inline VFloat16::Mask id_less(VFloat16 a, VFloat16 b) {
    return {_mm512_cmplt_epu32_mask(_mm512_castps_si512(a.v), _mm512_castps_si512(b.v))};
}

// a < b ? a : b and a > b ? a : b per lane (vminps and vmaxps pick b when either is NaN).
inline VFloat16 min(VFloat16 a, VFloat16 b) { return {_mm512_min_ps(a.v, b.v)}; }
inline VFloat16 max(VFloat16 a, VFloat16 b) { return {_mm512_max_ps(a.v, b.v)}; }
inline VFloat16 abs(VFloat16 a) {
    return {_mm512_castsi512_ps(_mm512_and_si512(_mm512_castps_si512(a.v), _mm512_set1_epi32(INT32_MAX)))};
}
/// The lanes set in `lanes`, packed to the front (the other lanes: zero). The register form:
/// vcompressps to memory is microcoded and slow on AMD's Zen 4.
inline VFloat16 compress(unsigned lanes, VFloat16 a) {
    return {_mm512_maskz_compress_ps(static_cast<__mmask16>(lanes), a.v)};
}

inline VFloat16::Mask mask_and(VFloat16::Mask a, VFloat16::Mask b) {
    return {static_cast<__mmask16>(a.m & b.m)};
}

}  // namespace glint::simd
