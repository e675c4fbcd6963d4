#pragma once
// The one ray-triangle test of Glint (Moeller & Trumbore 1997, "Fast, minimum storage
// ray-triangle intersection"), in the form Embree uses: one cross product per pair, the
// division deferred until the barycentric test has passed. Every tracer path (oracle, serial
// reference, SIMD leaves) performs exactly these float operations in this order, so their
// answers are bit-identical.

#include <cstdint>

#include "glint/ray.h"
#include "glint/triangle.h"

namespace glint {

/// Tests one ray against one triangle and, if it hits closer than `best` under the tie rule
/// (see ray.h), stores the hit in `best`. Returns whether `best` changed.
inline bool intersect_moller_trumbore(Vec3 origin, Vec3 direction, float tnear,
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

}  // namespace glint
