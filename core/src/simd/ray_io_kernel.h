#pragma once
// The two per-ray passes at the ends of a trace, written once against a vector type V:
// loading the caller's rays into the stream and the keys, and turning each ray's winning key
// into its hit. Both read W of the caller's Ray records at a time, a field across all lanes
// with one gather, so that the tests of every field run W lanes wide and without branches;
// on dense primary rays of a small scene the two passes took about a quarter of the frame as
// scalar loops. Include it only after the vector type, inside the target region of its ISA.

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <cassert>
#include <cstddef>
#include <cstdint>
#include <span>

#include "glint/moller_trumbore.h"
#include "../hit_key.h"
#include "kernels.h"

namespace glint::simd {

inline constexpr std::size_t kRayFloats = sizeof(Ray) / sizeof(float);
static_assert(sizeof(Ray) == kRayFloats * sizeof(float), "Ray is a record of floats");

// The places of a Ray's fields in its record, in floats, for V::gather.
inline constexpr std::size_t kOriginAt = offsetof(Ray, origin) / sizeof(float);
inline constexpr std::size_t kDirectionAt = offsetof(Ray, direction) / sizeof(float);
inline constexpr std::size_t kTnearAt = offsetof(Ray, tnear) / sizeof(float);
inline constexpr std::size_t kTfarAt = offsetof(Ray, tfar) / sizeof(float);
static_assert(sizeof(Vec3) == 3 * sizeof(float), "x, y, z follow each other");

/// The records of rays [base, base + W) of `rays`, for gathers: a lane past the last ray
/// reads the first one again, so nothing is read past the array.
template <int W>
std::array<const float*, W> ray_lanes(std::span<const Ray> rays, std::size_t base,
                                      std::size_t end) {
    std::array<const float*, W> lanes;
    for (std::size_t lane = 0; lane < W; ++lane) {
        lanes[lane] = reinterpret_cast<const float*>(&rays[base + lane < end ? base + lane : base]);
    }
    return lanes;
}

/// Asks for the Ray records of the block 8 blocks after the one at rays[base], a cache line
/// at a time: the lane-by-lane loads of a block start few requests at once, and with this
/// the loading pass took a third less time on dragon-room:4's primary rays.
template <int W>
void prefetch_blocks_ahead(std::span<const Ray> rays, std::size_t base) {
    constexpr std::size_t kAhead = 8 * W, kFloatsPerLine = 16;
    if (base + kAhead + W > rays.size()) return;
    const float* record = reinterpret_cast<const float*>(rays.data() + base + kAhead);
    for (std::size_t line = 0; line < W * kRayFloats; line += kFloatsPerLine) {
        __builtin_prefetch(record + line);
    }
}

template <typename V>
LoadedRays load_rays_with(std::span<const Ray> rays, std::size_t begin, std::size_t end,
                          Vec3 centre, RayStream out, std::atomic<std::uint64_t>* keys) {
    constexpr int W = V::kWidth;
    const V zero = V::broadcast(0.0f), inf = V::broadcast(kInfinity), minus_inf = -inf;
    const V least_direction = V::broadcast(kLeastDirection);
    const V centre_lanes[3] = {V::broadcast(centre[0]), V::broadcast(centre[1]),
                               V::broadcast(centre[2])};
    LoadedRays loaded;
    V least_tnear = inf, greatest_tnear = minus_inf;
    alignas(64) float key_t_lanes[W];
    for (std::size_t base = begin; base < end; base += W) {
        const std::size_t count = std::min<std::size_t>(W, end - base);
        prefetch_blocks_ahead<W>(rays, base);
        const auto lanes = ray_lanes<W>(rays, base, end);
        const auto field = [&](std::size_t offset) { return V::gather(lanes.data(), offset); };
        const V o[3] = {field(kOriginAt), field(kOriginAt + 1), field(kOriginAt + 2)};
        const V d[3] = {field(kDirectionAt), field(kDirectionAt + 1), field(kDirectionAt + 2)};
        const V tnear = field(kTnearAt), tfar = field(kTfarAt);
        // ray_is_traceable, lane by lane: |x| < inf fails for infinities and NaN.
        auto finite = abs(tnear) < inf;
        for (int axis = 0; axis < 3; ++axis) {
            finite = mask_and(finite, mask_and(abs(o[axis]) < inf, abs(d[axis]) < inf));
        }
        const auto long_enough = mask_or(mask_or(abs(d[0]) >= least_direction,
                                                 abs(d[1]) >= least_direction),
                                         abs(d[2]) >= least_direction);
        const auto traceable = mask_and(mask_and(finite, long_enough), tnear <= tfar);
        const unsigned valid = (1u << count) - 1;
        // Whole vectors: only the stream's last block has lanes past `end`, and they land in
        // the stream's slack.
        for (int axis = 0; axis < 3; ++axis) {
            o[axis].store(out.fields[RayField::ox + axis] + base);
            d[axis].store(out.fields[RayField::dx + axis] + base);
            loaded.below_centre[axis] +=
                std::popcount(V::bits(o[axis] < centre_lanes[axis]) & valid);
        }
        select(traceable, tfar, minus_inf).store(out.fields[RayField::tfar] + base);
        select(traceable, tfar + zero, inf).store(key_t_lanes);
        // The lanes past `end` repeat the block's first ray (ray_lanes), so they change
        // neither bound.
        least_tnear = min(select(traceable, tnear, inf), least_tnear);
        greatest_tnear = max(select(traceable, tnear, minus_inf), greatest_tnear);
        float* const ids = out.fields[RayField::id];
        for (std::size_t lane = 0; lane < count; ++lane) {
            const auto i = static_cast<std::uint32_t>(base + lane);
            ids[i] = std::bit_cast<float>(i);
            keys[i].store(hit_key(key_t_lanes[lane], kMissPrim), std::memory_order_relaxed);
        }
    }
    alignas(64) float least_lanes[W], greatest_lanes[W];
    least_tnear.store(least_lanes);
    greatest_tnear.store(greatest_lanes);
    for (int lane = 0; lane < W; ++lane) {
        loaded.least_tnear = std::min(loaded.least_tnear, least_lanes[lane]);
        loaded.greatest_tnear = std::max(loaded.greatest_tnear, greatest_lanes[lane]);
    }
    return loaded;
}

/// hit_point_near_triangle (moller_trumbore.h) lane by lane, with its operations in its
/// order.
template <typename V>
auto hit_point_near_triangle_lanes(const V (&o)[3], const V (&d)[3], V t, const V (&v0)[3],
                                   const V (&e1)[3], const V (&e2)[3]) {
    const auto max_abs3 = [](const V (&a)[3]) {
        return max(max(abs(a[0]), abs(a[1])), abs(a[2]));
    };
    V lo[3], hi[3];
    for (int axis = 0; axis < 3; ++axis) {
        const V v1 = v0[axis] + e1[axis], v2 = v0[axis] + e2[axis];
        lo[axis] = min(min(v0[axis], v1), v2);
        hi[axis] = max(max(v0[axis], v1), v2);
    }
    const V box_magnitude = max(max_abs3(lo), max_abs3(hi));
    const V slack = (box_magnitude + max_abs3(o)) * V::broadcast(kHitPointSlackRelative);
    auto near = t == t;  // true in every lane of a hit, whose t is finite
    for (int axis = 0; axis < 3; ++axis) {
        const V p = o[axis] + d[axis] * t;
        near = mask_and(near, mask_and(p >= lo[axis] - slack, p <= hi[axis] + slack));
    }
    return near;
}

/// Asks, in two steps, for what finish_hits reads of each winner: the record-table entry of
/// the winners of the block kRecordsAhead rays on, and the IntersectTriangle of those of the
/// block kTrianglesAhead rays on, whose entries the first step asked for earlier. A winner's
/// triangle is found through two dependent loads from tables of megabytes, in the order of
/// the rays, not of the triangles: without this the pass waited on each block's misses in
/// turn, and took 19 ns a ray of the full dragon's reflection rays at one thread, about 1.5
/// ms a frame (docs/performance.md, "Winners asked for ahead").
template <int W>
void prefetch_winners_ahead(const std::atomic<std::uint64_t>* keys, std::size_t base,
                            std::size_t end, const IntersectTriangle* intersect,
                            const std::uint32_t* records) {
    constexpr std::size_t kRecordsAhead = 8 * W, kTrianglesAhead = 4 * W;
    const auto winner = [&](std::size_t ray) {
        return prim_of_key(keys[ray].load(std::memory_order_relaxed));
    };
    if (base + kRecordsAhead + W <= end) {
        for (std::size_t lane = 0; lane < W; ++lane) {
            const std::uint32_t prim = winner(base + kRecordsAhead + lane);
            if (prim != kMissPrim) __builtin_prefetch(records + prim);
        }
    }
    if (base + kTrianglesAhead + W <= end) {
        for (std::size_t lane = 0; lane < W; ++lane) {
            const std::uint32_t prim = winner(base + kTrianglesAhead + lane);
            if (prim == kMissPrim) continue;
            const char* triangle = reinterpret_cast<const char*>(intersect + records[prim]);
            __builtin_prefetch(triangle);
            __builtin_prefetch(triangle + sizeof(IntersectTriangle) - 1);  // it may span two
        }
    }
}

template <typename V>
std::size_t finish_hits_with(std::span<const Ray> rays, std::size_t begin, std::size_t end,
                             const std::atomic<std::uint64_t>* keys,
                             const IntersectTriangle* intersect, const std::uint32_t* records,
                             Hit* hits, std::uint32_t* redo, bool prefetch_winners) {
    constexpr int W = V::kWidth;
    const V zero = V::broadcast(0.0f);
    const float* triangle_lanes[W];
    alignas(64) float t_out[W], u_out[W], v_out[W];
    std::uint32_t prims[W];
    std::size_t redo_count = 0;
    for (std::size_t base = begin; base < end; base += W) {
        const std::size_t count = std::min<std::size_t>(W, end - base);
        if (prefetch_winners) prefetch_winners_ahead<W>(keys, base, end, intersect, records);
        bool any_hit = false;
        unsigned near_bits = 0;  // the lanes whose winner's point is near its triangle
        for (int lane = 0; lane < W; ++lane) {
            const std::uint32_t prim =
                static_cast<std::size_t>(lane) < count
                    ? prim_of_key(keys[base + lane].load(std::memory_order_relaxed))
                    : kMissPrim;
            prims[lane] = prim;
            // A miss's lane computes on triangle 0 and is not stored.
            triangle_lanes[lane] = reinterpret_cast<const float*>(
                intersect + (prim == kMissPrim ? 0 : records[prim]));
            any_hit = any_hit || prim != kMissPrim;
        }
        if (any_hit) {
            prefetch_blocks_ahead<W>(rays, base);
            const auto lanes = ray_lanes<W>(rays, base, end);
            const auto ray = [&](std::size_t offset) { return V::gather(lanes.data(), offset); };
            // v0, e1, e2: nine floats (IntersectTriangle).
            const auto vertex = [&](std::size_t k) { return V::gather(triangle_lanes, k); };
            const V ox = ray(kOriginAt), oy = ray(kOriginAt + 1), oz = ray(kOriginAt + 2);
            const V dx = ray(kDirectionAt), dy = ray(kDirectionAt + 1), dz = ray(kDirectionAt + 2);
            const V v0x = vertex(0), v0y = vertex(1), v0z = vertex(2);
            const V e1x = vertex(3), e1y = vertex(4), e1z = vertex(5);
            const V e2x = vertex(6), e2y = vertex(7), e2z = vertex(8);
            // The operations of moller_trumbore_candidate, in its order: the winner's test
            // passed in the trace, so only t, u and v are computed again.
            const V ngx = e1y * e2z - e1z * e2y, ngy = e1z * e2x - e1x * e2z,
                    ngz = e1x * e2y - e1y * e2x;
            const V sx = ox - v0x, sy = oy - v0y, sz = oz - v0z;
            const V cx = sy * dz - sz * dy, cy = sz * dx - sx * dz, cz = sx * dy - sy * dx;
            const V det = -(dx * ngx + dy * ngy + dz * ngz);
            const V u = flip_sign(e2x * cx + e2y * cy + e2z * cz, det);
            const V v = flip_sign(-(e1x * cx + e1y * cy + e1z * cz), det);
            const V t = flip_sign(sx * ngx + sy * ngy + sz * ngz, det);
            const V abs_det = flip_sign(det, det);
            const V t_hit = t / abs_det + zero;
            t_hit.store(t_out);
            (u / abs_det).store(u_out);
            (v / abs_det).store(v_out);
            near_bits = V::bits(hit_point_near_triangle_lanes<V>(
                {ox, oy, oz}, {dx, dy, dz}, t_hit, {v0x, v0y, v0z}, {e1x, e1y, e1z},
                {e2x, e2y, e2z}));
        }
        for (std::size_t lane = 0; lane < count; ++lane) {
            const std::uint32_t prim = prims[lane];
            if (prim == kMissPrim) {
                hits[base + lane] = Hit{};
                continue;
            }
            assert(t_out[lane] == t_of_key(keys[base + lane].load(std::memory_order_relaxed)));
            hits[base + lane] = Hit{prim, t_out[lane], u_out[lane], v_out[lane]};
            if (!((near_bits >> lane) & 1)) {
                redo[redo_count++] = static_cast<std::uint32_t>(base + lane);
            }
        }
    }
    return redo_count;
}

}  // namespace glint::simd
