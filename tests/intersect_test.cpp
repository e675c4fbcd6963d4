// The hit semantics of ray.h, one property at a time, through the oracle and the DACRT
// reference (which must agree on every case).

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "glint/dacrt.h"
#include "glint/moller_trumbore.h"
#include "glint/oracle.h"
#include "test_support.h"

namespace glint {
namespace {

using testing::make_flat;

// A unit right triangle in the plane z = z0.
std::array<Vec3, 3> tri_at(float z0) { return {Vec3{0, 0, z0}, Vec3{1, 0, z0}, Vec3{0, 1, z0}}; }

Ray ray_along_z(Vec3 origin, float dz = 1.0f) {
    Ray r;
    r.origin = origin;
    r.direction = {0, 0, dz};
    return r;
}

// Traces one ray with both tracers and checks they agree.
Hit trace_both(const FlatScene& flat, const Ray& ray) {
    const Hit oracle = trace_oracle_one(flat, ray);
    std::vector<Hit> hits(1);
    trace_dacrt_reference(flat, std::span(&ray, 1), hits);
    EXPECT_TRUE(testing::hits_identical(std::span(&oracle, 1), hits));
    return oracle;
}

TEST(Intersect, BarycentricsReproduceTheHitPoint) {
    const FlatScene flat = make_flat({tri_at(2)});
    const Hit h = trace_both(flat, ray_along_z({0.25f, 0.5f, 0}));
    ASSERT_EQ(h.prim, 0u);
    EXPECT_FLOAT_EQ(h.t, 2.0f);
    // p = (1-u-v) v0 + u v1 + v v2 with v1 = (1,0), v2 = (0,1): u = x, v = y.
    EXPECT_FLOAT_EQ(h.u, 0.25f);
    EXPECT_FLOAT_EQ(h.v, 0.5f);
}

TEST(Intersect, TwoSided) {
    const FlatScene flat = make_flat({tri_at(2)});
    EXPECT_EQ(trace_both(flat, ray_along_z({0.2f, 0.2f, 0}, 1)).prim, 0u);
    EXPECT_EQ(trace_both(flat, ray_along_z({0.2f, 0.2f, 4}, -1)).prim, 0u);
}

TEST(Intersect, ClosestHitWins) {
    const FlatScene flat = make_flat({tri_at(5), tri_at(3), tri_at(4)});
    EXPECT_EQ(trace_both(flat, ray_along_z({0.2f, 0.2f, 0})).prim, 1u);
    EXPECT_EQ(trace_both(flat, ray_along_z({0.2f, 0.2f, 10}, -1)).prim, 0u);
}

TEST(Intersect, EqualTGoesToTheSmallerId) {
    // Three copies of the same triangle: whatever order the tracer visits them in, id 0 wins;
    // with the first copy removed from reach by tfar nothing changes the rule.
    const FlatScene flat = make_flat({tri_at(2), tri_at(2), tri_at(2)});
    const Hit h = trace_both(flat, ray_along_z({0.2f, 0.2f, 0}));
    EXPECT_EQ(h.prim, 0u);
    // Two triangles sharing an edge: a ray through the edge hits both at the same t.
    const FlatScene edge = make_flat({{Vec3{1, 0, 2}, Vec3{0, 1, 2}, Vec3{1, 1, 2}}, tri_at(2)});
    EXPECT_EQ(trace_both(edge, ray_along_z({0.5f, 0.5f, 0})).prim, 0u);
}

TEST(Intersect, TnearAndTfarAreInclusive) {
    const FlatScene flat = make_flat({tri_at(2)});
    Ray r = ray_along_z({0.2f, 0.2f, 0});
    r.tfar = 2.0f;
    EXPECT_EQ(trace_both(flat, r).prim, 0u);
    r.tfar = std::nextafter(2.0f, 0.0f);
    EXPECT_FALSE(trace_both(flat, r).is_hit());
    r.tfar = kInfinity;
    r.tnear = 2.0f;
    EXPECT_EQ(trace_both(flat, r).prim, 0u);
    r.tnear = std::nextafter(2.0f, 3.0f);
    EXPECT_FALSE(trace_both(flat, r).is_hit());
}

TEST(Intersect, NegativeTnearReachesBehindTheOrigin) {
    const FlatScene flat = make_flat({tri_at(-1)});
    Ray r = ray_along_z({0.2f, 0.2f, 0});
    EXPECT_FALSE(trace_both(flat, r).is_hit());
    r.tnear = -5.0f;
    const Hit h = trace_both(flat, r);
    EXPECT_EQ(h.prim, 0u);
    EXPECT_FLOAT_EQ(h.t, -1.0f);
}

TEST(Intersect, MissesAreCanonical) {
    const FlatScene flat = make_flat({tri_at(2)});
    const Hit h = trace_both(flat, ray_along_z({5, 5, 0}));
    EXPECT_EQ(h.prim, kMissPrim);
    EXPECT_EQ(h.t, kInfinity);
    EXPECT_EQ(h.u, 0.0f);
    EXPECT_EQ(h.v, 0.0f);
}

TEST(Intersect, ZeroAreaTrianglesNeverHit) {
    const FlatScene flat = make_flat({{Vec3{0, 0, 2}, Vec3{1, 0, 2}, Vec3{1, 0, 2}},
                                      {Vec3{0, 0, 2}, Vec3{0, 0, 2}, Vec3{0, 0, 2}},
                                      {Vec3{0, 0, 2}, Vec3{1, 1, 2}, Vec3{2, 2, 2}}});
    for (const Ray& r : {ray_along_z({0.5f, 0, 0}), ray_along_z({0, 0, 0}), ray_along_z({1, 1, 0})}) {
        EXPECT_FALSE(trace_both(flat, r).is_hit());
    }
    // Seen edge-on, a real triangle is not hit either (det == 0).
    Ray grazing;
    grazing.origin = {-1, 0.2f, 2};
    grazing.direction = {1, 0, 0};
    EXPECT_FALSE(trace_both(make_flat({tri_at(2)}), grazing).is_hit());
}

TEST(Intersect, InvalidRaysMiss) {
    const FlatScene flat = make_flat({tri_at(2)});
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const Ray good = ray_along_z({0.2f, 0.2f, 0});
    ASSERT_TRUE(trace_both(flat, good).is_hit());
    std::vector<Ray> bad(9, good);
    bad[0].origin.x = nan;
    bad[1].direction.z = nan;
    bad[2].origin.y = kInfinity;
    bad[3].direction = {0, 0, 0};
    bad[4].tnear = nan;
    bad[5].tfar = nan;
    bad[6].tnear = 3;
    bad[6].tfar = 1;  // tnear > tfar
    bad[7].direction.x = -kInfinity;
    bad[8].direction = {0, -0x1p-101f, 0x1.fffffep-101f};  // every component below 2^-100
    for (const Ray& r : bad) {
        EXPECT_FALSE(ray_is_traceable(r));
        EXPECT_FALSE(trace_both(flat, r).is_hit());
    }
}

// kLeastDirection is the bound: a direction of exactly 2^-100 along z hits at t = 2^101.
TEST(Intersect, TheLeastDirectionHits) {
    const FlatScene flat = make_flat({tri_at(2)});
    const Hit h = trace_both(flat, ray_along_z({0.2f, 0.2f, 0}, kLeastDirection));
    ASSERT_TRUE(h.is_hit());
    EXPECT_EQ(h.t, 0x1p101f);
}

// A triangle 1-2 float ulps across, 10^5 from the origin, and a ray from near the origin:
// Moeller-Trumbore's arithmetic passes it with t = 1, whose point o + t d lies about 1.7
// away from the triangle. Such a t names no point of the triangle, so it is no hit.
std::array<Vec3, 3> tiny_far_triangle() {
    return {Vec3{0x1.86a0cap+16f, -0x1.869eap+15f, 0x1.86a212p+14f},
            Vec3{0x1.86a0ccp+16f, -0x1.869eap+15f, 0x1.86a214p+14f},
            Vec3{0x1.86a0ccp+16f, -0x1.869ea2p+15f, 0x1.86a214p+14f}};
}
Ray ray_past_tiny_far_triangle() {
    Ray r;
    r.origin = {-0x1.61c85p-1f, 0x1.1c3068p+0f, 0x1.21edp-6f};
    r.direction = {0x1.869fc8p+16f, -0x1.86a026p+15f, 0x1.86a04ep+14f};
    return r;
}

TEST(Intersect, AHitMustNameAPointNearItsTriangle) {
    const auto v = tiny_far_triangle();
    const IntersectTriangle tri = make_intersect_triangle(v[0], v[1], v[2]);
    const Ray r = ray_past_tiny_far_triangle();
    Hit candidate;
    ASSERT_TRUE(moller_trumbore_candidate(r.origin, r.direction, 0, tri, 0, candidate))
        << "the case needs arithmetic that passes the edge tests";
    EXPECT_FALSE(hit_point_near_triangle(r.origin, r.direction, candidate.t, tri));
    Hit best;
    EXPECT_FALSE(intersect_moller_trumbore(r.origin, r.direction, 0, tri, 0, best));
    EXPECT_FALSE(trace_both(make_flat({v}), r).is_hit());
}

TEST(Intersect, HitPointSlackIsRelativeToTheMagnitudes) {
    // The unit triangle at z = 2, 1000 along x: the slack is 2^-17 x (1001 + 1000).
    const IntersectTriangle tri =
        make_intersect_triangle({1000, 0, 2}, {1001, 0, 2}, {1000, 1, 2});
    const Vec3 origin{1000, 0, 0}, direction{0, 0, 1};
    const float slack = (1001.0f + 1000.0f) * kHitPointSlackRelative;
    EXPECT_TRUE(hit_point_near_triangle(origin, direction, 2, tri));
    EXPECT_TRUE(hit_point_near_triangle(origin, direction, 2 + slack * 0.5f, tri));
    EXPECT_FALSE(hit_point_near_triangle(origin, direction, 2 + slack * 2, tri));
    EXPECT_FALSE(hit_point_near_triangle(origin, direction, 2 - slack * 2, tri));
    // An ordinary hit keeps its t.
    const Hit h = trace_both(make_flat({std::array<Vec3, 3>{Vec3{1000, 0, 2}, Vec3{1001, 0, 2},
                                                            Vec3{1000, 1, 2}}}),
                             ray_along_z({1000.25f, 0.5f, 0}));
    EXPECT_EQ(h.prim, 0u);
    EXPECT_EQ(h.t, 2.0f);
}

}  // namespace
}  // namespace glint
