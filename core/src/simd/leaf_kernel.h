#pragma once
// The leaf's all-pairs test, written once against a vector type V (VFloat1/4/8/16): W rays
// of the stream in the lanes, one triangle at a time broadcast to all of them, from a batch
// of the triangles' data copied together first (kLeafBatch). Per lane it performs the
// float arithmetic of intersect_moller_trumbore (moller_trumbore.h) in the same order, with
// its sign flips, which are exact, placed otherwise (see intersect_batch), so that every
// value it tests is that test's, bit for bit; and the tie rule of ray.h. u and v are not
// needed here (the tracer recomputes them for the winner). The last block's lanes past the
// stream's end compute on whatever the slack holds and are stored only into the slack of
// `best`. Include it only after the vector type, inside the target region of its ISA.

#include <algorithm>
#include <bit>
#include <cstddef>

#include "kernels.h"

namespace glint::simd {

/// How many triangles ahead the copy asks for a triangle's data (8 to 32 measured on the
/// full dragon, within a few percent of each other; 16 was best in most runs).
inline constexpr std::size_t kLeafPrefetchAhead = 16;

/// What a leaf's batch holds of a triangle: its record and its normal, computed once for
/// all the rays of the leaf. Plain floats: Vec3's initializers made every leaf zero its 6 KB
/// batch on the stack first (4.5% of the leaf's time on dragon-room:4's reflection rays).
struct LeafTriangle {
    float v0[3], e1[3], e2[3], ng[3];
};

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

// Every ray of `rays` against the triangles of one batch: batch[k] holds the data of
// triangles[k].
template <typename V>
void intersect_batch(const RayStream& rays, RayStarts starts, const LeafTriangle* batch,
                     std::span<const Triangle> triangles, LeafBest best) {
    constexpr std::size_t W = V::kWidth;
    constexpr unsigned kAllLanes = (1u << W) - 1;
    const V zero = V::broadcast(0.0f), inf = V::broadcast(kInfinity);
    for (std::size_t base = 0; base < rays.size; base += W) {
        const unsigned valid = rays.size - base >= W ? kAllLanes : (1u << (rays.size - base)) - 1;
        const auto load = [&](RayField f) { return V::load(rays.fields[f] + base); };
        const V ox = load(RayField::ox), oy = load(RayField::oy), oz = load(RayField::oz);
        const V dx = load(RayField::dx), dy = load(RayField::dy), dz = load(RayField::dz);
        const V near = starts.by_id ? own_tnear<V>(rays, base, valid, starts.by_id)
                                    : V::broadcast(starts.floor);
        V best_t = V::load(best.t + base), best_prim = V::load(best.prim + base);
        for (std::size_t k = 0; k < triangles.size(); ++k) {
            const LeafTriangle& tri = batch[k];
            // s = o - v0; c = s x d
            const V sx = ox - V::broadcast(tri.v0[0]), sy = oy - V::broadcast(tri.v0[1]),
                    sz = oz - V::broadcast(tri.v0[2]);
            const V cx = sy * dz - sz * dy, cy = sz * dx - sx * dz, cz = sx * dy - sy * dx;
            const V ngx = V::broadcast(tri.ng[0]), ngy = V::broadcast(tri.ng[1]),
                    ngz = V::broadcast(tri.ng[2]);
            // The scalar test takes det = -(d.ng), u = e2.c, v = -(e1.c), t = s.ng, and
            // flips the signs of u, v and t where det < 0. Sign flips are exact, so the same
            // values come from fewer flips: |det| = |d.ng|, v' = (e1.c) ^ sign(d.ng) and
            // u' = -u_neg with u_neg = (e2.c) ^ sign(d.ng) (where d.ng is 0 or NaN the test
            // fails either way). u' >= 0 is then u_neg <= 0, and u' + v' is v' - u_neg
            // (addition commutes, and x - y is x + (-y) in IEEE 754).
            const V d_dot_ng = dx * ngx + dy * ngy + dz * ngz;
            const V abs_det = abs(d_dot_ng);
            const V u_neg = flip_sign(V::broadcast(tri.e2[0]) * cx + V::broadcast(tri.e2[1]) * cy +
                                          V::broadcast(tri.e2[2]) * cz,
                                      d_dot_ng);
            const V v = flip_sign(V::broadcast(tri.e1[0]) * cx + V::broadcast(tri.e1[1]) * cy +
                                      V::broadcast(tri.e1[2]) * cz,
                                  d_dot_ng);
            const auto inside = mask_and(mask_and(abs_det > zero, u_neg <= zero),
                                         mask_and(v >= zero, v - u_neg <= abs_det));
            if ((V::bits(inside) & valid) == 0) continue;
            const V t = -flip_sign(sx * ngx + sy * ngy + sz * ngz, d_dot_ng);
            const V t_hit = t / abs_det + zero;  // + 0 turns -0 into +0, as in the scalar test
            const V id = V::broadcast(std::bit_cast<float>(triangles[k].id));
            const auto closer = mask_or(t_hit < best_t, mask_and(t_hit == best_t, id_less(id, best_prim)));
            const auto hit = mask_and(mask_and(inside, closer), mask_and(t_hit >= near, t_hit < inf));
            best_t = select(hit, t_hit, best_t);
            best_prim = select(hit, id, best_prim);
        }
        best_t.store(best.t + base);
        best_prim.store(best.prim + base);
    }
}

template <typename V>
void intersect_leaf_with(const RayStream& rays, RayStarts starts,
                         std::span<const Triangle> triangles, const IntersectTriangle* by_id,
                         LeafBest best) {
    LeafTriangle batch[kLeafBatch];
    for (std::size_t first = 0; first < triangles.size(); first += kLeafBatch) {
        const std::size_t count = std::min(kLeafBatch, triangles.size() - first);
        for (std::size_t k = first; k < first + count; ++k) {
            if (k + kLeafPrefetchAhead < triangles.size()) {
                prefetch_for_leaf(by_id[triangles[k + kLeafPrefetchAhead].id]);
            }
            const IntersectTriangle& tri = by_id[triangles[k].id];
            const Vec3 ng = tri.normal();
            batch[k - first] = {{tri.v0.x, tri.v0.y, tri.v0.z},
                                {tri.e1.x, tri.e1.y, tri.e1.z},
                                {tri.e2.x, tri.e2.y, tri.e2.z},
                                {ng.x, ng.y, ng.z}};
        }
        intersect_batch<V>(rays, starts, batch, triangles.subspan(first, count), best);
    }
}

}  // namespace glint::simd
