#pragma once
// The leaf's all-pairs test, written once against a vector type V (VFloat1/4/8/16), in two
// orientations: W rays of the stream in the lanes and one triangle at a time broadcast to
// all of them (intersect_leaf_with), or W triangles in the lanes and one ray at a time
// broadcast (intersect_leaf_triangle_lanes_with). Either copies its triangles' data
// together first, a batch of kLeafBatch at a time, and tests pairs with test_pair_block.
// Per lane that performs the float arithmetic of moller_trumbore_candidate
// (moller_trumbore.h) in the same order, with its sign flips, which are exact, placed
// otherwise (see test_pair_block), so that every value it tests is that test's, bit for
// bit; and the tie rule of ray.h. u and v are not needed here (the tracer recomputes them
// for the winner). The last block's lanes past the stream's end compute on whatever the
// slack holds and are stored only into the slack of `best`. Include it only after the
// vector type, inside the target region of its ISA.

#include <algorithm>
#include <array>
#include <bit>
#include <cstddef>

#include "kernels.h"

namespace glint::simd {

/// How many triangles ahead the copy asks for a triangle's data (8 to 32 measured on the
/// full dragon, within a few percent of each other; 16 was best in most runs).
inline constexpr std::size_t kLeafPrefetchAhead = 16;

/// What a leaf's batch holds of a triangle: its record, its normal, computed once for all
/// the rays of the leaf, and its scene id (Hit::prim), which the tie rule compares.
struct LeafField {
    enum : int { v0x, v0y, v0z, e1x, e1y, e1z, e2x, e2y, e2z, ngx, ngy, ngz, id, kCount };
};

/// A batch entry for the leaf with the rays in the lanes, whose triangles are broadcast.
/// Plain floats: Vec3's initializers made every leaf zero its 6 KB batch on the stack first
/// (4.5% of the leaf's time on dragon-room:4's reflection rays).
struct LeafTriangle {
    float field[LeafField::kCount];
};

/// The batch of the leaf with the triangles in the lanes: one array per field, so that one
/// load gives W triangles' values of a field. The lanes past the batch's last triangle, up
/// to a whole vector, hold zeros: a zero normal gives |det| = 0, which fails the test.
struct LeafTriangleLanes {
    alignas(64) float field[LeafField::kCount][kLeafBatch];
};

/// The fields of a triangle's batch entry, in LeafField order.
inline std::array<float, LeafField::kCount> leaf_fields(const IntersectTriangle& tri,
                                                       std::uint32_t prim) {
    const Vec3 ng = tri.normal();
    return {tri.v0.x, tri.v0.y, tri.v0.z, tri.e1.x, tri.e1.y, tri.e1.z, tri.e2.x,
            tri.e2.y, tri.e2.z, ng.x,     ng.y,     ng.z,     std::bit_cast<float>(prim)};
}

/// A triangle's 36 bytes lie in one cache line or straddle two.
inline void prefetch_for_leaf(const IntersectTriangle& tri) {
    const char* p = reinterpret_cast<const char*>(&tri);
    __builtin_prefetch(p);
    __builtin_prefetch(p + sizeof(IntersectTriangle) - 1);
}

/// The tnear of the stream's rays [base, base + W), each read from the caller's ray of its
/// id; a lane not in `valid` (past the stream's end, where the ids are the slack's) reads
/// ray 0's.
template <typename V>
V own_tnear(const RayStream& rays, std::size_t base, unsigned valid, const Ray* by_id) {
    const float* lanes[V::kWidth];
    for (int lane = 0; lane < V::kWidth; ++lane) {
        const std::uint32_t id = (valid >> lane) & 1 ? rays.ray_id(base + lane) : 0;
        lanes[lane] = &by_id[id].tnear;
    }
    return V::gather(lanes, 0);
}

/// One block of W pairs, lane by lane: a ray's origin o, direction d and start `near`
/// against a triangle whose field f is tri(f) (a broadcast where one triangle fills the
/// lanes, W triangles' values where they are in the lanes; read only where needed). Where a
/// lane's pair hits, and is closer than (best_t, best_prim) by the tie rule, it lowers them.
/// `valid`: the lanes that hold pairs. Only they decide whether t is computed, but the
/// others are not masked out of the update: the caller makes them harmless (the rays' leaf
/// stores them into the slack of `best`; the triangles' leaf gives them zero triangles,
/// which fail the edge tests). Returns whether t was computed.
template <typename V, typename TriangleField>
inline bool test_pair_block(const V (&o)[3], const V (&d)[3], V near, TriangleField tri,
                            unsigned valid, V& best_t, V& best_prim) {
    using F = LeafField;
    const V zero = V::broadcast(0.0f), inf = V::broadcast(kInfinity);
    // s = o - v0; c = s x d
    const V sx = o[0] - tri(F::v0x), sy = o[1] - tri(F::v0y), sz = o[2] - tri(F::v0z);
    const V cx = sy * d[2] - sz * d[1], cy = sz * d[0] - sx * d[2], cz = sx * d[1] - sy * d[0];
    const V ngx = tri(F::ngx), ngy = tri(F::ngy), ngz = tri(F::ngz);
    // The scalar test takes det = -(d.ng), u = e2.c, v = -(e1.c), t = s.ng, and flips the
    // signs of u, v and t where det < 0. Sign flips are exact, so the same values come from
    // fewer flips: |det| = |d.ng|, v' = (e1.c) ^ sign(d.ng) and u' = -u_neg with u_neg =
    // (e2.c) ^ sign(d.ng) (where d.ng is 0 or NaN the test fails either way). u' >= 0 is then
    // u_neg <= 0, and u' + v' is v' - u_neg (addition commutes, and x - y is x + (-y) in
    // IEEE 754).
    const V d_dot_ng = d[0] * ngx + d[1] * ngy + d[2] * ngz;
    const V abs_det = abs(d_dot_ng);
    const V u_neg = flip_sign(tri(F::e2x) * cx + tri(F::e2y) * cy + tri(F::e2z) * cz, d_dot_ng);
    const V v = flip_sign(tri(F::e1x) * cx + tri(F::e1y) * cy + tri(F::e1z) * cz, d_dot_ng);
    const auto inside = mask_and(mask_and(abs_det > zero, u_neg <= zero),
                                 mask_and(v >= zero, v - u_neg <= abs_det));
    if ((V::bits(inside) & valid) == 0) return false;
    const V t = -flip_sign(sx * ngx + sy * ngy + sz * ngz, d_dot_ng);
    const V t_hit = t / abs_det + zero;  // + 0 turns -0 into +0, as in the scalar test
    const V id = tri(F::id);
    const auto closer =
        mask_or(t_hit < best_t, mask_and(t_hit == best_t, id_less(id, best_prim)));
    const auto hit =
        mask_and(mask_and(inside, closer), mask_and(t_hit >= near, t_hit < inf));
    best_t = select(hit, t_hit, best_t);
    best_prim = select(hit, id, best_prim);
    return true;
}

// Every ray of `rays` against the `count` triangles of one batch.
template <typename V>
void intersect_batch(const RayStream& rays, RayStarts starts, const LeafTriangle* batch,
                     std::size_t count, LeafBest best) {
    constexpr std::size_t W = V::kWidth;
    constexpr unsigned kAllLanes = (1u << W) - 1;
    for (std::size_t base = 0; base < rays.size; base += W) {
        const unsigned valid = rays.size - base >= W ? kAllLanes : (1u << (rays.size - base)) - 1;
        const auto load = [&](RayField f) { return V::load(rays.fields[f] + base); };
        const V o[3] = {load(RayField::ox), load(RayField::oy), load(RayField::oz)};
        const V d[3] = {load(RayField::dx), load(RayField::dy), load(RayField::dz)};
        const V near = starts.by_id ? own_tnear<V>(rays, base, valid, starts.by_id)
                                    : V::broadcast(starts.floor);
        V best_t = V::load(best.t + base), best_prim = V::load(best.prim + base);
        for (std::size_t k = 0; k < count; ++k) {
            const auto tri = [&](int f) { return V::broadcast(batch[k].field[f]); };
            test_pair_block<V>(o, d, near, tri, valid, best_t, best_prim);
        }
        best_t.store(best.t + base);
        best_prim.store(best.prim + base);
    }
}

/// The leaf's triangles a batch of kLeafBatch at a time: store(k, fields) puts the fields of
/// the batch's k-th triangle (leaf_fields) into the batch, then test(first, count) tests the
/// batch of triangles[first, first + count). The copy prefetches kLeafPrefetchAhead
/// triangles ahead. A triangle's data and scene id are its record's (Triangle::id).
template <typename Store, typename Test>
void for_each_leaf_batch(std::span<const Triangle> triangles, const IntersectTriangle* intersect,
                         const std::uint32_t* prims, Store store, Test test) {
    for (std::size_t first = 0; first < triangles.size(); first += kLeafBatch) {
        const std::size_t count = std::min(kLeafBatch, triangles.size() - first);
        for (std::size_t k = first; k < first + count; ++k) {
            if (k + kLeafPrefetchAhead < triangles.size()) {
                prefetch_for_leaf(intersect[triangles[k + kLeafPrefetchAhead].id]);
            }
            const std::uint32_t record = triangles[k].id;
            store(k - first, leaf_fields(intersect[record], prims[record]));
        }
        test(first, count);
    }
}

template <typename V>
void intersect_leaf_with(const RayStream& rays, RayStarts starts,
                         std::span<const Triangle> triangles,
                         const IntersectTriangle* intersect, const std::uint32_t* prims,
                         LeafBest best) {
    LeafTriangle batch[kLeafBatch];
    for_each_leaf_batch(
        triangles, intersect, prims,
        [&](std::size_t k, const auto& fields) {
            std::copy_n(fields.begin(), LeafField::kCount, batch[k].field);
        },
        [&](std::size_t, std::size_t count) {
            intersect_batch<V>(rays, starts, batch, count, best);
        });
}

/// One ray at a time, broadcast, against W triangles of the batch at a time, with
/// test_pair_block as the rays-in-lanes leaf: every pair's values are bit for bit the same.
/// Each lane keeps the best of its triangles under the tie rule, from the ray's best so
/// far; the ray's best is then the least of its lanes' by (t, prim), which is what testing
/// the triangles one after another gives, since that too keeps the least candidate by
/// (t, prim).
template <typename V>
void intersect_batch_triangle_lanes(const RayStream& rays, RayStarts starts,
                                    const LeafTriangleLanes& batch, std::size_t count,
                                    LeafBest best) {
    constexpr std::size_t W = V::kWidth;
    constexpr unsigned kAllLanes = (1u << W) - 1;
    alignas(64) float lane_t[W], lane_prim[W];
    for (std::size_t r = 0; r < rays.size; ++r) {
        const auto ray = [&](RayField f) { return V::broadcast(rays.fields[f][r]); };
        const V o[3] = {ray(RayField::ox), ray(RayField::oy), ray(RayField::oz)};
        const V d[3] = {ray(RayField::dx), ray(RayField::dy), ray(RayField::dz)};
        const V near =
            V::broadcast(starts.by_id ? starts.by_id[rays.ray_id(r)].tnear : starts.floor);
        V best_t = V::broadcast(best.t[r]), best_prim = V::broadcast(best.prim[r]);
        bool tested_t = false;
        for (std::size_t base = 0; base < count; base += W) {
            const unsigned valid = count - base >= W ? kAllLanes : (1u << (count - base)) - 1;
            const auto tri = [&](int f) { return V::load(batch.field[f] + base); };
            tested_t = test_pair_block<V>(o, d, near, tri, valid, best_t, best_prim) || tested_t;
        }
        if (!tested_t) continue;  // no lane changed
        best_t.store(lane_t);
        best_prim.store(lane_prim);
        float t = best.t[r];
        auto prim = std::bit_cast<std::uint32_t>(best.prim[r]);
        for (std::size_t lane = 0; lane < W; ++lane) {
            const auto lane_id = std::bit_cast<std::uint32_t>(lane_prim[lane]);
            if (lane_t[lane] < t || (lane_t[lane] == t && lane_id < prim)) {
                t = lane_t[lane];
                prim = lane_id;
            }
        }
        best.t[r] = t;
        best.prim[r] = std::bit_cast<float>(prim);
    }
}

template <typename V>
void intersect_leaf_triangle_lanes_with(const RayStream& rays, RayStarts starts,
                                        std::span<const Triangle> triangles,
                                        const IntersectTriangle* intersect,
                                        const std::uint32_t* prims, LeafBest best) {
    constexpr std::size_t W = V::kWidth;
    LeafTriangleLanes batch;
    for_each_leaf_batch(
        triangles, intersect, prims,
        [&](std::size_t k, const auto& fields) {
            for (int f = 0; f < LeafField::kCount; ++f) batch.field[f][k] = fields[f];
        },
        [&](std::size_t, std::size_t count) {
            const std::size_t padded = (count + W - 1) / W * W;
            for (int f = 0; f < LeafField::kCount; ++f) {
                std::fill(batch.field[f] + count, batch.field[f] + padded, 0.0f);
            }
            intersect_batch_triangle_lanes<V>(rays, starts, batch, count, best);
        });
}

}  // namespace glint::simd
