#pragma once
// The grid that the recursion's triangle boxes count in (Triangle): 32,767 steps of one size
// on every axis from the low corner of the frame's scene box. One size on all axes keeps
// lengths in steps comparable across axes, so that the longest axis in steps is the longest
// in the world. A triangle's box is rounded outwards to whole steps, and a box in steps is
// widened by `slack` on its way back to the world, so that every world box the filters see
// holds its triangles: the split only decides which rays a leaf tests, never what they hit.

#include <immintrin.h>

#include <cstddef>
#include <cstdint>

#include "glint/aabb.h"
#include "glint/triangle.h"

namespace glint {

struct TriangleGrid {
    /// Grid coordinates run from 0 to this; a box of the scene covers at most kSteps - 1.
    /// 15 bits, so that lo + hi (Triangle::centroid2) fits in 16: the AVX-512 split adds
    /// them in 16-bit lanes.
    static constexpr float kSteps = 32767.0f;

    Vec3 origin{0, 0, 0};  // the world position of step 0 on every axis
    float step = 1;        // world length of a step
    float inv_step = 1;
    float slack = 0;  // covers the rounding of quantising and of world_box (triangle_grid.cpp)

    /// The grid of a scene whose vertices lie in `box` (any box: empty, flat or huge).
    static TriangleGrid covering(const Aabb& box);

    /// A triangle's record, its box rounded outwards to whole steps.
    Triangle triangle(Vec3 v0, Vec3 v1, Vec3 v2, std::uint32_t id) const {
        return triangle(_mm_setr_ps(v0.x, v0.y, v0.z, 0), _mm_setr_ps(v1.x, v1.y, v1.z, 0),
                        _mm_setr_ps(v2.x, v2.y, v2.z, 0), id);
    }
    /// The same from corners already in SSE registers (x, y, z in lanes 0-2, lane 3
    /// ignored), as flattening loads them. Inline: it quantises every triangle of every
    /// frame.
    Triangle triangle(__m128 v0, __m128 v1, __m128 v2, std::uint32_t id) const;

    /// A box in steps, in the world, widened by slack (an empty box stays empty).
    Aabb world_box(const Aabb& grid_box) const {
        const Vec3 margin{slack, slack, slack};
        return {origin + grid_box.lo * step - margin, origin + grid_box.hi * step + margin};
    }
};

// In SSE2 (lanes x, y, z; lane 3 unused), with no branches and no round trip through
// memory. The low side rounds down and the high side up, both clamped to [0, kSteps]. An
// axis on which a corner is NaN (a non-finite vertex) takes the whole axis: minps and maxps
// alone would pass over the NaN.
inline Triangle TriangleGrid::triangle(__m128 a, __m128 b, __m128 c, std::uint32_t id) const {
    const __m128 o = _mm_setr_ps(origin.x, origin.y, origin.z, 0), inv = _mm_set1_ps(inv_step);
    const __m128 zero = _mm_setzero_ps(), steps = _mm_set1_ps(kSteps);
    const __m128 lo = _mm_mul_ps(_mm_sub_ps(_mm_min_ps(_mm_min_ps(a, b), c), o), inv);
    const __m128 hi = _mm_mul_ps(_mm_sub_ps(_mm_max_ps(_mm_max_ps(a, b), c), o), inv);
    const __m128 nan = _mm_or_ps(_mm_cmpunord_ps(a, b), _mm_cmpunord_ps(c, c));
    const __m128 lo_clamped = _mm_andnot_ps(nan, _mm_min_ps(_mm_max_ps(lo, zero), steps));
    const __m128 hi_inside = _mm_max_ps(_mm_min_ps(hi, steps), zero);
    const __m128 hi_clamped = _mm_or_ps(_mm_and_ps(nan, steps), _mm_andnot_ps(nan, hi_inside));
    const __m128i lo_steps = _mm_cvttps_epi32(lo_clamped);  // truncation: the floor here
    const __m128i hi_whole = _mm_cvttps_epi32(hi_clamped);
    // Up by one where the truncation lost a fraction (the mask is -1 there).
    const __m128i hi_steps = _mm_sub_epi32(
        hi_whole, _mm_castps_si128(_mm_cmplt_ps(_mm_cvtepi32_ps(hi_whole), hi_clamped)));
    // The record in one register: 16-bit lanes lo x y z, hi x y z, then the id. The steps
    // fit in 15 bits, so the signed saturation of packs keeps them; lane 3 of the pack is
    // dropped by shifting the hi side down one lane.
    const __m128i packed = _mm_packs_epi32(lo_steps, hi_steps);  // lo x y z ., hi x y z .
    const __m128i lo_lanes = _mm_setr_epi16(-1, -1, -1, 0, 0, 0, 0, 0);
    const __m128i hi_lanes = _mm_setr_epi16(0, 0, 0, -1, -1, -1, 0, 0);
    const __m128i record = _mm_or_si128(
        _mm_or_si128(_mm_and_si128(packed, lo_lanes),
                     _mm_and_si128(_mm_srli_si128(packed, 2), hi_lanes)),
        _mm_slli_si128(_mm_cvtsi32_si128(static_cast<int>(id)), 12));
    static_assert(sizeof(Triangle) == 16 && offsetof(Triangle, hi) == 6 &&
                      offsetof(Triangle, id) == 12,
                  "Triangle is lo, hi, id in 16 bytes");
    Triangle t;
    _mm_storeu_si128(reinterpret_cast<__m128i*>(&t), record);
    return t;
}

}  // namespace glint
