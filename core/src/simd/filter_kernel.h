#pragma once
// The ray-box filter, written once against a vector type V (VFloat1/4/8/16): W rays of a
// stream at a time against a box. Per lane it performs exactly the float operations of
// ray_overlaps_box (ray_box.h) with tnear = the trace's RayStarts::floor, in the same order,
// so that every ISA keeps the same rays.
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

/// A box's planes, moved out by its margin, where the rays start, and the box's
/// ordering_centre, broadcast.
template <typename V>
struct BoxLanes {
    V lo[3], hi[3], tnear, centre[3];
    BoxLanes(const Aabb& box, float box_margin, float tnear_floor)
        : tnear(V::broadcast(tnear_floor)) {
        const Vec3 c = ordering_centre(box);
        for (int axis = 0; axis < 3; ++axis) {
            lo[axis] = V::broadcast(box.lo[axis] - box_margin);
            hi[axis] = V::broadcast(box.hi[axis] + box_margin);
            centre[axis] = V::broadcast(c[axis]);
        }
    }
};

/// What a block's slab tests against every box share: the inverse directions, and the
/// origins shifted by the rays' margins, up for the boxes' low planes and down for their
/// high ones.
template <typename V>
struct SlabLanes {
    V inv[3], o_low[3], o_high[3];
};

/// A block of W records, one vector per field.
template <typename V>
struct RayBlock {
    V f[kRayFields];

    void load(const RayStream& rays, std::size_t at) {
        for (int k = 0; k < kRayFields; ++k) f[k] = V::load(rays.fields[k] + at);
    }

    /// Per lane: safe_inverse of the directions (the same select and the same division) and
    /// the origins plus and minus ray_margin, as ray_overlaps_box computes them.
    SlabLanes<V> slab() const {
        SlabLanes<V> s;
        const V tiny = V::broadcast(kTinyDirection);
        const V o[3] = {f[ox], f[oy], f[oz]};
        const V margin = V::broadcast(kBoxMarginRelative) *
                         max(max(abs(o[0]), abs(o[1])), abs(o[2]));
        for (int axis = 0; axis < 3; ++axis) {
            const V d = f[dx + axis];
            s.inv[axis] = V::broadcast(1.0f) / select(abs(d) < tiny, flip_sign(tiny, d), d);
            s.o_low[axis] = o[axis] + margin;
            s.o_high[axis] = o[axis] - margin;
        }
        return s;
    }

    /// ray_overlaps_box per lane, as bits.
    unsigned overlaps(const BoxLanes<V>& box, const SlabLanes<V>& s) const {
        V t_enter = box.tnear, t_exit = f[tfar];
        for (int axis = 0; axis < 3; ++axis) {
            const V t0 = (box.lo[axis] - s.o_low[axis]) * s.inv[axis];
            const V t1 = (box.hi[axis] - s.o_high[axis]) * s.inv[axis];
            t_enter = max(min(t0, t1), t_enter);
            t_exit = min(max(t1, t0), t_exit);
        }
        return V::bits(t_enter <= t_exit);
    }

    /// Adds the lanes in `lanes`, kept for `box`, to the counts of `result`.
    void count(unsigned lanes, const BoxLanes<V>& box, FilterResult& result) const {
        result.count += static_cast<std::size_t>(std::popcount(lanes));
        for (int axis = 0; axis < 3; ++axis) {
            result.below_centre[axis] += static_cast<std::size_t>(
                std::popcount(V::bits(f[ox + axis] < box.centre[axis]) & lanes));
        }
    }

    /// Stores the lanes in `lanes`, packed, at record `at` of `out`, writing whole vectors
    /// (out must have slack past the records written, as every RayStreamStorage has). No
    /// lanes, no stores: coherent streams give many blocks whose rays a filter keeps all or
    /// drops all, and a first-generation EPYC stores a ymm register as two halves, one a
    /// cycle (docs/performance-history.md).
    void store_packed(unsigned lanes, const RayStream& out, std::size_t at) const {
        if (lanes == 0) return;
        for (int k = 0; k < kRayFields; ++k) compress(lanes, f[k]).store(out.fields[k] + at);
    }

    /// The same, but writing no record at or past `end`: those are not ours (the rays of
    /// an enclosing node, or another chunk's).
    void store_packed_until(unsigned lanes, const RayStream& out, std::size_t at,
                            std::size_t end) const {
        constexpr std::size_t W = V::kWidth;
        if (at + W <= end) {
            store_packed(lanes, out, at);
            return;
        }
        const auto n = static_cast<std::size_t>(std::popcount(lanes));
        for (int k = 0; k < kRayFields; ++k) {
            float packed[W];
            compress(lanes, f[k]).store(packed);
            std::memcpy(out.fields[k] + at, packed, n * sizeof(float));
        }
    }
};

template <typename V>
unsigned valid_lanes(std::size_t at, std::size_t n) {
    constexpr std::size_t W = V::kWidth;
    return n - at >= W ? (1u << W) - 1 : (1u << (n - at)) - 1;
}

/// Calls block(at, valid) for each block of a stream of n rays, with valid = its lanes that
/// are rays, and kLast = whether it is the last block and masked. Only that block may write
/// past the stream's end, so only it needs store_packed_until; with that check in the loop,
/// GCC kept every block's vectors on the stack for it, eight more stores a block.
template <typename V, typename Block>
[[gnu::always_inline]] inline void for_each_block(std::size_t n, Block&& block) {
    constexpr std::size_t W = V::kWidth;
    std::size_t at = 0;
    for (; at + W <= n; at += W) block.template operator()<false>(at, (1u << W) - 1);
    if (at < n) block.template operator()<true>(at, valid_lanes<V>(at, n));
}

/// The PartitionKernel of kernels.h.
template <typename V>
FilterResult partition_rays_with(RayStream rays, float tnear, const Aabb& box,
                                 float box_margin, RayStream scratch) {
    const BoxLanes<V> lanes(box, box_margin, tnear);
    const std::size_t n = rays.size;
    FilterResult kept;
    std::size_t dropped = 0;
    for_each_block<V>(n, [&]<bool kLast>(std::size_t at, unsigned valid) {
        RayBlock<V> block;
        block.load(rays, at);
        const unsigned keep = block.overlaps(lanes, block.slab()) & valid;
        const unsigned drop = valid & ~keep;
        if constexpr (kLast) {
            block.store_packed_until(keep, rays, kept.count, n);
        } else {
            block.store_packed(keep, rays, kept.count);
        }
        block.store_packed(drop, scratch, dropped);
        block.count(keep, lanes, kept);
        dropped += static_cast<std::size_t>(std::popcount(drop));
    });
    for (int k = 0; k < kRayFields; ++k) {
        std::memcpy(rays.fields[k] + kept.count, scratch.fields[k], dropped * sizeof(float));
    }
    return kept;
}

/// Both boxes of a split, broadcast, and the filter of a block against both.
template <typename V>
struct SplitBoxes {
    BoxLanes<V> near, far;

    SplitBoxes(const Aabb& near_box, float near_margin, const Aabb& far_box, float far_margin,
               float tnear)
        : near(near_box, near_margin, tnear), far(far_box, far_margin, tnear) {}

    struct Sides {
        unsigned near, far;
    };
    /// The lanes of `valid` that may hit inside each box, counted into `result`.
    Sides filter(const RayBlock<V>& block, unsigned valid, SplitResult& result) const {
        const SlabLanes<V> slab = block.slab();  // once for both boxes
        const Sides sides{block.overlaps(near, slab) & valid, block.overlaps(far, slab) & valid};
        block.count(sides.near, near, result.near);
        block.count(sides.far, far, result.far);
        return sides;
    }
};

/// The SplitKernel of kernels.h: one pass for both children.
template <typename V>
SplitResult split_rays_with(RayStream rays, float tnear, const Aabb& near_box,
                            float near_margin, const Aabb& far_box, float far_margin,
                            RayStream far_out) {
    const SplitBoxes<V> boxes(near_box, near_margin, far_box, far_margin, tnear);
    const std::size_t n = rays.size;
    SplitResult result;
    for_each_block<V>(n, [&]<bool kLast>(std::size_t at, unsigned valid) {
        RayBlock<V> block;
        block.load(rays, at);
        const std::size_t near_at = result.near.count, far_at = result.far.count;
        const auto sides = boxes.filter(block, valid, result);
        block.store_packed(sides.far, far_out, far_at);
        if constexpr (kLast) {
            block.store_packed_until(sides.near, rays, near_at, n);
        } else {
            block.store_packed(sides.near, rays, near_at);
        }
    });
    return result;
}

/// The SplitSidesKernel of kernels.h: the SplitKernel's filters, block for block.
template <typename V>
SplitResult split_sides_with(RayStream rays, std::size_t begin, std::size_t end, float tnear,
                             const Aabb& near_box, float near_margin, const Aabb& far_box,
                             float far_margin, std::uint32_t* sides) {
    static_assert(V::kWidth <= 16, "a side's bits are 16 of a word");
    const SplitBoxes<V> boxes(near_box, near_margin, far_box, far_margin, tnear);
    SplitResult result;
    for (std::size_t at = begin; at < end; at += V::kWidth) {
        RayBlock<V> block;
        block.load(rays, at);
        const auto found = boxes.filter(block, valid_lanes<V>(at, end), result);
        *sides++ = found.near | found.far << 16;
    }
    return result;
}

/// The SplitPlaceKernel of kernels.h.
template <typename V>
void split_place_with(RayStream rays, std::size_t begin, std::size_t end,
                      const std::uint32_t* sides, const SplitPlace& place) {
    const bool place_near = place.near_out.fields[0] != nullptr;
    const bool place_far = place.far_out.fields[0] != nullptr;
    std::size_t near_at = place.near_at, far_at = place.far_at;
    for (std::size_t at = begin; at < end; at += V::kWidth) {
        RayBlock<V> block;
        block.load(rays, at);
        const std::uint32_t side = *sides++;
        const unsigned near = side & 0xFFFFu, far = side >> 16;
        if (place_near) block.store_packed_until(near, place.near_out, near_at, place.near_end);
        if (place_far) block.store_packed_until(far, place.far_out, far_at, place.far_end);
        near_at += static_cast<std::size_t>(std::popcount(near));
        far_at += static_cast<std::size_t>(std::popcount(far));
    }
}

}  // namespace glint::simd
