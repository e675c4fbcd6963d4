#pragma once
// The one ray-triangle test of Glint (Moeller & Trumbore 1997, "Fast, minimum storage
// ray-triangle intersection"), in the form Embree uses: one cross product per pair, the
// division deferred until the barycentric test has passed. Every tracer path (oracle, serial
// reference, SIMD leaves) performs exactly these float operations in this order, so their
// answers are bit-identical.

#include <cmath>
#include <cstdint>

#include "glint/ray.h"
#include "glint/triangle.h"

namespace glint {

/// How far from its triangle's box, relative to the magnitudes of the box and of the ray's
/// origin, a hit's point o + t d may lie. ray_box.h's filters widen a box by twice this (its
/// margin for the box plus its margin for the origin), so that no filter drops a ray whose
/// hit the test below keeps.
inline constexpr float kHitPointSlackRelative = 1.0f / 131072.0f;

/// Whether the point o + t d that a hit's t gives lies within the triangle's box, widened by
/// kHitPointSlackRelative x (max |coordinate| of the box + max |coordinate| of o). Where the
/// ray grazes the triangle, or the triangle is small against its distance from the origin,
/// Moeller-Trumbore's t can be off by more than any fixed margin of the filters; such a t
/// names no point near the triangle and is not a hit.
inline bool hit_point_near_triangle(Vec3 origin, Vec3 direction, float t,
                                    const IntersectTriangle& tri) {
    const Vec3 v1 = tri.v0 + tri.e1, v2 = tri.v0 + tri.e2;
    const Vec3 lo = min(min(tri.v0, v1), v2), hi = max(max(tri.v0, v1), v2);
    const auto max_abs3 = [](Vec3 a) {
        const float x = std::fabs(a.x), y = std::fabs(a.y), z = std::fabs(a.z);
        const float xy = x > y ? x : y;
        return xy > z ? xy : z;
    };
    const float box_magnitude = max_abs3(lo) > max_abs3(hi) ? max_abs3(lo) : max_abs3(hi);
    const float slack = (box_magnitude + max_abs3(origin)) * kHitPointSlackRelative;
    const Vec3 p = origin + direction * t;
    return p.x >= lo.x - slack && p.x <= hi.x + slack && p.y >= lo.y - slack &&
           p.y <= hi.y + slack && p.z >= lo.z - slack && p.z <= hi.z + slack;
}

/// The arithmetic test of one ray against one triangle, without hit_point_near_triangle:
/// if it hits closer than `best` under the tie rule (see ray.h), stores the hit in `best`.
/// Returns whether `best` changed. The SIMD leaves perform this, pair by pair.
inline bool moller_trumbore_candidate(Vec3 origin, Vec3 direction, float tnear,
                                      const IntersectTriangle& tri, std::uint32_t prim,
                                      Hit& best) {
    const Vec3 ng = tri.normal();
    const Vec3 s = origin - tri.v0;
    const Vec3 c = cross(s, direction);
    const float det = -dot(direction, ng);
    float u = dot(tri.e2, c);
    float v = -dot(tri.e1, c);
    float t = dot(s, ng);
    // Move the sign of det onto u, v, t so the tests below need no division.
    const float abs_det = det < 0 ? -det : det;
    if (det < 0) {
        u = -u;
        v = -v;
        t = -t;
    }
    // Written so that NaN fails every comparison; abs_det == 0 for zero-area triangles and
    // for rays parallel to the plane.
    if (!(abs_det > 0 && u >= 0 && v >= 0 && u + v <= abs_det)) return false;
    // + 0.0f turns a t of -0 into +0: equal t must mean equal bits, for the tie rule and for
    // the parallel tracer's (t, prim) keys.
    const float t_hit = t / abs_det + 0.0f;
    // t / abs_det may overflow to +inf for a nearly parallel ray: that is not a hit.
    if (!(t_hit >= tnear && t_hit < kInfinity)) return false;
    if (!hit_is_closer(t_hit, prim, best.t, best.prim)) return false;
    best = Hit{prim, t_hit, u / abs_det, v / abs_det};
    return true;
}

/// Tests one ray against one triangle: a hit is a candidate of moller_trumbore_candidate
/// whose point lies near the triangle (hit_point_near_triangle). If it hits closer than
/// `best` under the tie rule, stores the hit in `best`. Returns whether `best` changed.
inline bool intersect_moller_trumbore(Vec3 origin, Vec3 direction, float tnear,
                                      const IntersectTriangle& tri, std::uint32_t prim,
                                      Hit& best) {
    Hit candidate = best;
    if (!moller_trumbore_candidate(origin, direction, tnear, tri, prim, candidate)) return false;
    if (!hit_point_near_triangle(origin, direction, candidate.t, tri)) return false;
    best = candidate;
    return true;
}

}  // namespace glint
