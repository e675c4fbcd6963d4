#pragma once
// Rays and hits, and the one statement of what a hit is.
//
// Semantics (every tracer in Glint and its tests follow them):
//  - A ray hits the triangle with the smallest t such that tnear <= t <= tfar.
//  - Triangles are two-sided.
//  - On equal t the smaller triangle id wins.
//  - tfar = +inf means "no limit". A ray with a non-finite origin, direction or tnear, a NaN
//    tfar, a vanishing direction (every component below kLeastDirection in magnitude, zero
//    included) or tnear > tfar misses everything (see ray_is_traceable).
//  - Zero-area triangles (e1 x e2 == 0 in float) never hit.
//  - A hit's point o + t d lies near its triangle: within its box widened by a slack
//    relative to the magnitudes (hit_point_near_triangle in moller_trumbore.h), so that a t
//    that float arithmetic got far wrong is not a hit.
//  - Barycentrics follow Moeller-Trumbore: p = (1-u-v)*v0 + u*v1 + v*v2.

#include <cmath>
#include <cstdint>
#include <limits>

#include "glint/vec.h"

namespace glint {

inline constexpr std::uint32_t kMissPrim = 0xFFFFFFFFu;
inline constexpr float kInfinity = std::numeric_limits<float>::infinity();

struct Ray {
    Vec3 origin;
    Vec3 direction;  // need not be unit length; t is measured in units of |direction|
    float tnear = 0.0f;
    float tfar = kInfinity;
    std::uint32_t id = 0;
};

struct Hit {
    std::uint32_t prim = kMissPrim;  // triangle id, or kMissPrim
    float t = kInfinity;             // +inf on a miss
    float u = 0.0f;                  // 0 on a miss
    float v = 0.0f;                  // 0 on a miss

    bool is_hit() const { return prim != kMissPrim; }
    friend bool operator==(const Hit&, const Hit&) = default;
};
static_assert(sizeof(Hit) == 16, "Hit is a 16-byte record in .hits files");

/// A direction needs a component of at least this magnitude, 2^-100, to hit anything. Below
/// it t (in units of |direction|) exceeds 2^100 times the distance travelled, and the
/// filters' slab test, whose inverted directions must stay finite, could not bound it
/// (ray_box.h, kTinyDirection).
inline constexpr float kLeastDirection = 0x1p-100f;

/// True when the ray can hit anything under the semantics above.
inline bool ray_is_traceable(const Ray& r) {
    const bool vanishing = std::fabs(r.direction.x) < kLeastDirection &&
                           std::fabs(r.direction.y) < kLeastDirection &&
                           std::fabs(r.direction.z) < kLeastDirection;
    // Written so that NaN fails: !(tnear <= tfar) is true for a NaN tfar.
    return is_finite(r.origin) && is_finite(r.direction) && std::isfinite(r.tnear) &&
           !vanishing && r.tnear <= r.tfar;
}

/// The tie rule: does a candidate (t, prim) beat the current best (best_t, best_prim)?
/// A miss has best_prim = kMissPrim, the largest id, so a hit at exactly tfar is accepted.
inline bool hit_is_closer(float t, std::uint32_t prim, float best_t, std::uint32_t best_prim) {
    return t < best_t || (t == best_t && prim < best_prim);
}

}  // namespace glint
