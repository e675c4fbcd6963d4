#pragma once
// An independent judge of hits: every ray against every triangle in double precision, with a
// different test from Glint's (the ray meets the triangle's plane, then the point is tested
// against the three edges), and tolerances for what float arithmetic cannot decide.
//
// The oracle (glint/oracle.h) shares Glint's float Moeller-Trumbore test, so it can say that
// the tracers are exact but not that the test itself is right: that t is measured from the
// origin in units of |direction|, that tnear and tfar bound it, that u and v weigh v1 and v2,
// that the nearest triangle wins. This check can. Where float arithmetic may go either way
// (a point within a relative tolerance of an edge or of tnear or tfar, two triangles at
// nearly equal t, a ray nearly in a triangle's plane, a sliver) several answers are right;
// elsewhere exactly one is, and it must be the one given.

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "glint/flat_scene.h"
#include "glint/ray.h"
#include "glint/scene.h"

namespace glint::testing {

struct DoublePrecisionVerdict {
    std::size_t rays = 0;
    std::size_t decided_hits = 0;    // rays with exactly one right answer, a hit
    std::size_t decided_misses = 0;  // rays with exactly one right answer, a miss
    std::size_t undecided = 0;       // rays with several right answers (given one of them)
    std::size_t wrong = 0;           // answers no tolerance allows
    std::string first_wrong;         // what the first wrong answer was, for the test's message
};

/// Judges hits[i] as the answer to rays[i] against the triangles of `flat` (v0, v0 + e1,
/// v0 + e2 in double: exactly the triangle the float test sees). A hit must name a triangle
/// that the ray may meet within [tnear, tfar], with no triangle met clearly nearer, its t
/// within tolerance of the double one and its u, v naming the same point; a miss must have
/// no triangle met clearly. Rays that cannot be traced (ray_is_traceable) must miss.
DoublePrecisionVerdict judge_in_double_precision(const FlatScene& flat, std::span<const Ray> rays,
                                                 std::span<const Hit> hits);

/// Traces the rays with trace_dacrt and judges its hits: every answer right, and at least
/// `min_decided_hits` of them hits that only one triangle could give, so that the case
/// judges hits and not only misses and near calls. `where` names the case. Returns the hits.
std::vector<Hit> expect_right_in_double_precision(const FlatScene& flat, std::span<const Ray> rays,
                                                  std::size_t min_decided_hits,
                                                  const std::string& where);

/// The same on a scene's camera rays at width x height (9 in 10 of them decided hits, the
/// room being closed) and on their reflection and diffuse rays (8 in 10, and at least
/// `min_secondary` of each kind, so that the reflective object is in view).
void expect_scene_right_in_double_precision(const Scene& scene, int width, int height,
                                            std::size_t min_secondary);

}  // namespace glint::testing
