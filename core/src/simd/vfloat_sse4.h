#pragma once
// Four lanes of SSE4.1. Include only inside a region compiled for sse4.1.

#include <immintrin.h>

namespace glint::simd {

struct VFloat4 {
    static constexpr int kWidth = 4;
    struct Mask {
        __m128 m;
    };
    __m128 v;

    static VFloat4 load(const float* p) { return {_mm_loadu_ps(p)}; }
    static VFloat4 broadcast(float f) { return {_mm_set1_ps(f)}; }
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

inline VFloat4::Mask mask_and(VFloat4::Mask a, VFloat4::Mask b) { return {_mm_and_ps(a.m, b.m)}; }

}  // namespace glint::simd
