#pragma once
// The ray-box filter of divide-and-conquer tracing, made conservative.
//
// A filter may keep a ray that misses a box (that only costs time) but must never drop a ray
// whose Moeller-Trumbore test would report the closest hit inside it, or the tracer would
// disagree with the oracle. The test's t can be far off where a ray grazes a triangle or the
// triangle is small against its distance, so the test keeps a hit only where o + t d lies
// within the triangle's box widened by 2^-17 of the magnitudes of the box and of the ray's
// origin (hit_point_near_triangle). A box is widened by 2^-16 of its magnitude and of the
// origin's: twice that, which leaves the slab test's own rounding (a few float ulps) far
// inside.

#include <cmath>
#include <limits>

#include "glint/aabb.h"
#include "glint/moller_trumbore.h"
#include "glint/ray.h"

namespace glint {

inline constexpr float kBoxMarginRelative = 1.0f / 65536.0f;
static_assert(kBoxMarginRelative >= 2 * kHitPointSlackRelative,
              "a box's margins must hold every point a hit may name");

inline float max_abs(Vec3 a) {
    const float x = std::fabs(a.x), y = std::fabs(a.y), z = std::fabs(a.z);
    return x > y ? (x > z ? x : z) : (y > z ? y : z);
}

/// The margin a ray contributes: relative to its origin.
inline float ray_margin(Vec3 origin) { return kBoxMarginRelative * max_abs(origin); }

/// Per-ray values the slab test needs, computed once per ray.
struct RaySlab {
    Vec3 origin;
    Vec3 inv_direction;  // finite: zero components are replaced by a tiny value of their sign
    float tnear = 0;
    float margin = 0;  // ray_margin(origin)
};

/// Direction components smaller than this (zeros and subnormals) are replaced by it, with
/// their sign: 1/kTinyDirection = 2^126 stays finite, so (lo - o) * inv is never NaN. A
/// replaced component narrows its slab's interval, to about +-2^126 times the margins
/// (2^-16 of the magnitudes), while a hit lies at most 2 / |largest component| times those
/// magnitudes away in t: so no hit is dropped while some component reaches 2^-109, and
/// traceable rays have one of at least kLeastDirection = 2^-100 (ray.h). (It was 1e-20,
/// which could drop the hits of rays whose components were all below about 1e-15.)
inline constexpr float kTinyDirection = std::numeric_limits<float>::min();

inline float safe_inverse(float d) {
    // A select, no branch; the SIMD filter (simd/filter_kernel.h) does the same per lane.
    return 1.0f / (std::fabs(d) < kTinyDirection ? std::copysign(kTinyDirection, d) : d);
}

inline RaySlab make_ray_slab(const Ray& r) {
    return {r.origin,
            {safe_inverse(r.direction.x), safe_inverse(r.direction.y),
             safe_inverse(r.direction.z)},
            r.tnear,
            ray_margin(r.origin)};
}

/// The margin a box contributes: relative to its own coordinates.
inline float box_margin(const Aabb& b) {
    const float lo = max_abs(b.lo), hi = max_abs(b.hi);
    return kBoxMarginRelative * (lo > hi ? lo : hi);
}

/// Does the ray pass through the box at some t in [tnear, tmax], with each slab widened by
/// the box's margin and the ray's? Conservative; never NaN. The box's margin moves the box's
/// planes out and the ray's shifts the origin away from each of them, so that a filter
/// computes the moved planes once per box and the shifted origins once per ray, whatever the
/// number of boxes it tests the ray against.
inline bool ray_overlaps_box(Vec3 origin, Vec3 inv_direction, float ray_margin, float tnear,
                             float tmax, const Aabb& b, float box_margin) {
    float t_enter = tnear, t_exit = tmax;
    for (int axis = 0; axis < 3; ++axis) {
        const float t0 = ((b.lo[axis] - box_margin) - (origin[axis] + ray_margin)) *
                         inv_direction[axis];
        const float t1 = ((b.hi[axis] + box_margin) - (origin[axis] - ray_margin)) *
                         inv_direction[axis];
        const float lo = t0 < t1 ? t0 : t1;
        const float hi = t0 < t1 ? t1 : t0;
        t_enter = lo > t_enter ? lo : t_enter;
        t_exit = hi < t_exit ? hi : t_exit;
    }
    return t_enter <= t_exit;
}

inline bool ray_overlaps_box(const RaySlab& r, const Aabb& b, float margin_of_box, float tmax) {
    return ray_overlaps_box(r.origin, r.inv_direction, r.margin, r.tnear, tmax, b,
                            margin_of_box);
}

}  // namespace glint
