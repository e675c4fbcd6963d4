#pragma once
// Eight lanes of AVX2 (no FMA). Include only inside a region compiled for avx2.

#include <immintrin.h>

namespace glint::simd {

struct VFloat8 {
    static constexpr int kWidth = 8;
    struct Mask {
        __m256 m;
    };
    __m256 v;

    static VFloat8 load(const float* p) { return {_mm256_loadu_ps(p)}; }
    static VFloat8 broadcast(float f) { return {_mm256_set1_ps(f)}; }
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

inline VFloat8::Mask mask_and(VFloat8::Mask a, VFloat8::Mask b) { return {_mm256_and_ps(a.m, b.m)}; }

}  // namespace glint::simd
