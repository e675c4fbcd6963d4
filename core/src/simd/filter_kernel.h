#pragma once
// The ray-box filter, written once against a vector type V (VFloat1/4/8/16): W rays of a
// stream at a time against one box. Per lane it performs exactly the float operations of
// ray_overlaps_box (ray_box.h), in the same order, so that every ISA keeps the same rays.
// The rays kept are packed with compress() and stored at a write cursor; a cursor never
// passes the block being read, so the in-place partition only overwrites rays it has
// already loaded. The last block is masked (its loads may read past the stream's end, into
// the storage's slack or rays of an enclosing node, whose lanes are dropped). Include it
// only after the vector type, inside the target region of its ISA.

#include <bit>
#include <cstring>

#include "glint/ray_box.h"
#include "kernels.h"

namespace glint::simd {

template <typename V, bool kInPlace>
FilterResult filter_rays_with(RayStream rays, const Aabb& box, float box_margin, RayStream out) {
    constexpr std::size_t W = V::kWidth;
    constexpr unsigned kAllLanes = W == 32 ? ~0u : (1u << W) - 1;
    const V lo[3] = {V::broadcast(box.lo.x), V::broadcast(box.lo.y), V::broadcast(box.lo.z)};
    const V hi[3] = {V::broadcast(box.hi.x), V::broadcast(box.hi.y), V::broadcast(box.hi.z)};
    const V margin_of_box = V::broadcast(box_margin);
    const V relative = V::broadcast(kBoxMarginRelative);
    const V zero = V::broadcast(0.0f);
    const std::size_t n = rays.size;
    std::size_t kept = 0, dropped = 0;
    FilterResult result;

    for (std::size_t r = 0; r < n; r += W) {
        const unsigned valid = n - r >= W ? kAllLanes : (1u << (n - r)) - 1;
        V f[kRayFields];
        for (int k = 0; k < kRayFields; ++k) f[k] = V::load(rays.fields[k] + r);

        // ray_overlaps_box with margin = box margin + ray_margin(origin).
        const V o[3] = {f[ox], f[oy], f[oz]};
        const V inv[3] = {f[ix], f[iy], f[iz]};
        const V margin = margin_of_box + relative * max(max(abs(o[0]), abs(o[1])), abs(o[2]));
        V t_enter = f[tnear], t_exit = f[tfar];
        for (int axis = 0; axis < 3; ++axis) {
            const V t0 = (lo[axis] - margin - o[axis]) * inv[axis];
            const V t1 = (hi[axis] + margin - o[axis]) * inv[axis];
            t_enter = max(min(t0, t1), t_enter);
            t_exit = min(max(t1, t0), t_exit);
        }
        const unsigned keep = V::bits(t_enter <= t_exit) & valid;
        const unsigned drop = valid & ~keep;
        const std::size_t keep_count = static_cast<std::size_t>(std::popcount(keep));
        for (int axis = 0; axis < 3; ++axis) {
            result.positive[axis] += static_cast<std::size_t>(
                std::popcount(V::bits(f[dx + axis] >= zero) & keep));
        }

        for (int k = 0; k < kRayFields; ++k) {
            const V packed = compress(keep, f[k]);
            if (!kInPlace) {
                packed.store(out.fields[k] + kept);  // out has slack past its end
            } else if (kept + W <= n) {
                packed.store(rays.fields[k] + kept);
            } else {  // the last block: store only the rays kept, not past the stream's end
                float lanes[W];
                packed.store(lanes);
                std::memcpy(rays.fields[k] + kept, lanes, keep_count * sizeof(float));
            }
            if (kInPlace) compress(drop, f[k]).store(out.fields[k] + dropped);
        }
        kept += keep_count;
        dropped += static_cast<std::size_t>(std::popcount(drop));
    }
    if (kInPlace) {
        for (int k = 0; k < kRayFields; ++k) {
            std::memcpy(rays.fields[k] + kept, out.fields[k], dropped * sizeof(float));
        }
    }
    result.count = kept;
    return result;
}

}  // namespace glint::simd
