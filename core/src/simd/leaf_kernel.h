#pragma once
// The leaf kernel, written once against a vector type V (VFloat1/4/8/16): one ray against
// V::kWidth triangles at a time. Per lane it performs exactly the float operations of
// intersect_moller_trumbore (moller_trumbore.h), in the same order; the tie rule and the
// final divisions for u and v run per winning lane in scalar code (IEEE division gives the
// same bits in scalar and vector form). Include it only after the vector type, inside the
// target region of its ISA.

#include "leaf_block.h"

namespace glint::simd {

template <typename V>
void intersect_leaf_with(const LeafBlock& block, Vec3 o, Vec3 d, float tnear, Hit& best) {
    constexpr int W = V::kWidth;
    const V ox = V::broadcast(o.x), oy = V::broadcast(o.y), oz = V::broadcast(o.z);
    const V dx = V::broadcast(d.x), dy = V::broadcast(d.y), dz = V::broadcast(d.z);
    const V zero = V::broadcast(0.0f), near = V::broadcast(tnear), inf = V::broadcast(kInfinity);
    using B = LeafBlock;
    for (std::size_t base = 0; base < block.count; base += W) {
        const auto load = [&](B::Component c) { return V::load(block.at(c) + base); };
        // s = o - v0; c = s x d
        const V sx = ox - load(B::v0x), sy = oy - load(B::v0y), sz = oz - load(B::v0z);
        const V cx = sy * dz - sz * dy, cy = sz * dx - sx * dz, cz = sx * dy - sy * dx;
        const V ngx = load(B::ngx), ngy = load(B::ngy), ngz = load(B::ngz);
        const V det = -(dx * ngx + dy * ngy + dz * ngz);
        V u = load(B::e2x) * cx + load(B::e2y) * cy + load(B::e2z) * cz;
        V v = -(load(B::e1x) * cx + load(B::e1y) * cy + load(B::e1z) * cz);
        V t = sx * ngx + sy * ngy + sz * ngz;
        // The sign of det moves onto u, v, t (for det = -0 or NaN the test fails either way).
        const V abs_det = flip_sign(det, det);
        u = flip_sign(u, det);
        v = flip_sign(v, det);
        t = flip_sign(t, det);
        unsigned lanes = V::bits(
            mask_and(mask_and(abs_det > zero, u >= zero), mask_and(v >= zero, u + v <= abs_det)));
        if (lanes == 0) continue;
        const V t_hit = t / abs_det + zero;  // + 0 turns -0 into +0, as in the scalar kernel
        lanes &= V::bits(mask_and(t_hit >= near, t_hit < inf));
        if (lanes == 0) continue;

        float th[W], uu[W], vv[W], ad[W];
        t_hit.store(th);
        u.store(uu);
        v.store(vv);
        abs_det.store(ad);
        while (lanes != 0) {
            const int lane = __builtin_ctz(lanes);
            lanes &= lanes - 1;
            const std::uint32_t id = block.ids[base + static_cast<std::size_t>(lane)];
            if (hit_is_closer(th[lane], id, best.t, best.prim)) {
                best = Hit{id, th[lane], uu[lane] / ad[lane], vv[lane] / ad[lane]};
            }
        }
    }
}

}  // namespace glint::simd
