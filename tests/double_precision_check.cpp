#include "double_precision_check.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <vector>

#include "glint/camera_rays.h"
#include "glint/dacrt.h"
#include "glint/moller_trumbore.h"
#include "test_support.h"

namespace glint::testing {
namespace {

using V3 = Eigen::Vector3d;
V3 to_double(Vec3 v) { return {v.x, v.y, v.z}; }
double max_abs(const V3& a) { return a.cwiseAbs().maxCoeff(); }

constexpr double kInf = std::numeric_limits<double>::infinity();

// A float carries 24 bits (a relative error of 6e-8 a step); Glint's test loses a few more
// to its differences and cross products. 1e-5 of the magnitudes involved is far above that
// and far below any real gap between the triangles of the scenes tested.
constexpr double kRelativeTolerance = 1e-5;
// A ray this close to a triangle's plane (the cosine of its angle to the plane's normal)
// meets it at a t too ill-conditioned to judge: it may meet the triangle anywhere it passes
// the triangle's box, or nowhere.
constexpr double kGrazingCosine = 1e-6;
// A triangle whose edges are this close to parallel (|e1 x e2| against |e1| |e2|) has a
// normal that float rounding dominates (zero, perhaps: zero-area triangles never hit), so
// neither its plane nor whether it is hit can be judged: like a grazing ray, it may be met
// anywhere the ray passes its box.
constexpr double kSliverSine = 1e-6;

struct Triangle64 {
    V3 v0, e1, e2;
};

// What one ray does at one triangle.
struct Meeting {
    enum Kind { never, maybe, surely } kind = never;
    double t_lo = kInf, t_hi = kInf;  // where its t may lie
    double point_slack = kInf;        // how far the point that u and v name may lie from it
};

struct Ray64 {
    V3 o, d;
    double tnear, tfar;
};

// The segment [t0, t1] of the ray against the box of the triangle widened by `margin`:
// the t interval inside it, or an empty one (first above second).
std::pair<double, double> segment_in_box(const Ray64& r, const Triangle64& tri, double margin,
                                         double t0, double t1) {
    const V3 a = tri.v0, b = tri.v0 + tri.e1, c = tri.v0 + tri.e2;
    const V3 lo = a.cwiseMin(b).cwiseMin(c).array() - margin;
    const V3 hi = a.cwiseMax(b).cwiseMax(c).array() + margin;
    const V3 &o = r.o, &d = r.d;
    for (int k = 0; k < 3; ++k) {
        if (d[k] == 0) {
            if (o[k] < lo[k] || o[k] > hi[k]) return {1, 0};
            continue;
        }
        double ta = (lo[k] - o[k]) / d[k], tb = (hi[k] - o[k]) / d[k];
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
    }
    return {t0, t1};
}

Meeting meet(const Ray64& r, const Triangle64& tri) {
    const V3 n = tri.e1.cross(tri.e2);
    const double area2 = n.norm();
    if (area2 == 0) return {};  // zero area in double is zero area in float
    const bool sliver = area2 <= kSliverSine * tri.e1.norm() * tri.e2.norm();
    const V3 v1 = tri.v0 + tri.e1, v2 = tri.v0 + tri.e2;
    // The float test works on o - v0, e1 and e2 alone (each rounded relative to its own
    // size), so its errors scale with them, not with how far from the origin they are.
    const double magnitude = std::max({max_abs(r.o - tri.v0), max_abs(tri.e1), max_abs(tri.e2)});
    const double cosine = std::fabs(r.d.dot(n)) / (area2 * r.d.norm());

    Meeting m;
    if (cosine < kGrazingCosine || sliver) {
        // Glint's rule for where a hit's point may lie (moller_trumbore.h), or the tolerance.
        const double box_magnitude = std::max({max_abs(tri.v0), max_abs(v1), max_abs(v2)});
        const double margin =
            std::max(kRelativeTolerance * magnitude,
                     2 * double{kHitPointSlackRelative} * (box_magnitude + max_abs(r.o)));
        const auto [t0, t1] = segment_in_box(r, tri, margin, r.tnear, r.tfar);
        if (t0 > t1) return {};
        m.kind = Meeting::maybe;
        m.t_lo = t0;
        m.t_hi = t1;
        return m;
    }
    const double t = (tri.v0 - r.o).dot(n) / r.d.dot(n);
    const V3 p = r.o + r.d * t;
    const double eps = kRelativeTolerance * std::max(magnitude, max_abs(p - tri.v0));
    // An error of eps in the point along the ray is eps / cosine along it, and as much
    // across the triangle at worst.
    const double t_slack = eps / (cosine * r.d.norm());
    const double across = eps / cosine + eps;
    // Signed distances of p from the three edges' lines, in the plane (positive inside).
    const auto inside_by = [&](const V3& a, const V3& b) {
        return (b - a).cross(p - a).dot(n) / (area2 * (b - a).norm());
    };
    const double margin =
        std::min({inside_by(tri.v0, v1), inside_by(v1, v2), inside_by(v2, tri.v0)});
    m.t_lo = t - t_slack;
    m.t_hi = t + t_slack;
    m.point_slack = 2 * across;
    if (margin < -across || m.t_hi < r.tnear || m.t_lo > r.tfar) return {};
    const bool surely = margin > across && m.t_lo >= r.tnear && m.t_hi <= r.tfar;
    m.kind = surely ? Meeting::surely : Meeting::maybe;
    return m;
}

}  // namespace

DoublePrecisionVerdict judge_in_double_precision(const FlatScene& flat, std::span<const Ray> rays,
                                                 std::span<const Hit> hits) {
    std::vector<Triangle64> tris;
    tris.reserve(flat.size());
    for (std::size_t id = 0; id < flat.size(); ++id) {  // by id, as hits name them
        const IntersectTriangle& t = flat.intersect[flat.records[id]];
        tris.push_back({to_double(t.v0), to_double(t.e1), to_double(t.e2)});
    }
    DoublePrecisionVerdict verdict;
    verdict.rays = rays.size();
    const auto wrong = [&](std::size_t i, const std::string& why) {
        if (verdict.wrong++ == 0) {
            std::ostringstream s;
            const Ray& r = rays[i];
            s << "ray " << i << " (o " << r.origin.x << ' ' << r.origin.y << ' ' << r.origin.z
              << ", d " << r.direction.x << ' ' << r.direction.y << ' ' << r.direction.z
              << ", t in [" << r.tnear << ", " << r.tfar << "]) given prim " << hits[i].prim
              << " t " << hits[i].t << " u " << hits[i].u << " v " << hits[i].v << ": " << why;
            verdict.first_wrong = s.str();
        }
    };

    std::vector<Meeting> meetings(tris.size());
    for (std::size_t i = 0; i < rays.size(); ++i) {
        const Hit& given = hits[i];
        if (!ray_is_traceable(rays[i])) {
            if (given.is_hit()) {
                wrong(i, "the ray cannot be traced, yet hits");
            } else {
                ++verdict.decided_misses;
            }
            continue;
        }
        const Ray64 r{to_double(rays[i].origin), to_double(rays[i].direction), rays[i].tnear,
                      rays[i].tfar};
        // The nearest t that a sure meeting reaches; meetings that begin past it are
        // clearly farther. Then how many meetings may be the nearest.
        double nearest_sure = kInf;
        for (std::size_t k = 0; k < tris.size(); ++k) {
            meetings[k] = meet(r, tris[k]);
            if (meetings[k].kind == Meeting::surely) {
                nearest_sure = std::min(nearest_sure, meetings[k].t_hi);
            }
        }
        std::size_t contenders = 0;
        for (const Meeting& m : meetings) {
            contenders += (m.kind != Meeting::never && m.t_lo <= nearest_sure) ? 1 : 0;
        }

        if (!given.is_hit()) {
            if (nearest_sure < kInf) {
                wrong(i, "a miss, yet the ray surely meets a triangle");
            } else if (contenders == 0) {
                ++verdict.decided_misses;
            } else {
                ++verdict.undecided;
            }
            continue;
        }
        if (given.prim >= tris.size()) {
            wrong(i, "no such triangle");
            continue;
        }
        const Meeting& m = meetings[given.prim];
        const Triangle64& tri = tris[given.prim];
        const V3 named = tri.v0 + tri.e1 * given.u + tri.e2 * given.v;
        const V3 reached = r.o + r.d * static_cast<double>(given.t);
        if (m.kind == Meeting::never) {
            wrong(i, "the ray does not meet that triangle within [tnear, tfar]");
        } else if (m.t_lo > nearest_sure) {
            wrong(i, "another triangle is surely nearer");
        } else if (given.t < m.t_lo || given.t > m.t_hi) {
            wrong(i, "t is not where the ray meets the triangle, in [" + std::to_string(m.t_lo) +
                         ", " + std::to_string(m.t_hi) + "]");
        } else if (max_abs(named - reached) > m.point_slack) {
            wrong(i, "u and v name a point " + std::to_string(max_abs(named - reached)) +
                         " from the one that t reaches");
        } else if (m.kind == Meeting::surely && contenders == 1) {
            ++verdict.decided_hits;
        } else {
            ++verdict.undecided;
        }
    }
    return verdict;
}

std::vector<Hit> expect_right_in_double_precision(const FlatScene& flat, std::span<const Ray> rays,
                                                  std::size_t min_decided_hits,
                                                  const std::string& where) {
    std::vector<Hit> hits(rays.size());
    trace_dacrt(flat, rays, hits);
    const DoublePrecisionVerdict v = judge_in_double_precision(flat, rays, hits);
    std::printf("[ judged   ] %s: %zu rays, %zu decided hits, %zu decided misses, %zu undecided\n",
                where.c_str(), v.rays, v.decided_hits, v.decided_misses, v.undecided);
    EXPECT_EQ(v.wrong, 0u) << where << ": " << v.wrong << " wrong, the first: " << v.first_wrong;
    EXPECT_GE(v.decided_hits, min_decided_hits)
        << where << ": " << v.decided_hits << " decided hits, " << v.decided_misses
        << " decided misses, " << v.undecided << " undecided of " << v.rays;
    return hits;
}

void expect_scene_right_in_double_precision(const Scene& scene, int width, int height,
                                            std::size_t min_secondary) {
    const FlatScene flat = flat_of(scene);
    const std::vector<Ray> primary = small_camera_rays(scene, width, height);
    const std::vector<Hit> hits =
        expect_right_in_double_precision(flat, primary, primary.size() * 9 / 10, "camera rays");
    for (const SecondaryKind kind : {SecondaryKind::reflect, SecondaryKind::diffuse}) {
        const std::vector<Ray> rays = secondary_rays(flat, primary, hits, kind, 5);
        const std::string where =
            kind == SecondaryKind::reflect ? "reflection rays" : "diffuse rays";
        ASSERT_GE(rays.size(), min_secondary) << where;
        expect_right_in_double_precision(flat, rays, rays.size() * 8 / 10, where);
    }
}

}  // namespace glint::testing
