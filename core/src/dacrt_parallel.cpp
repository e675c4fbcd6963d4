// The task-parallel divide-and-conquer tracer.
//
// Design (docs/tracer.md has the measured trade-offs):
//  - Rays move as 48-byte records. A node partitions its span in place for the near child,
//    recurses, then partitions the same span for the far child (each child re-filters the
//    parent's rays, as in Mora's DACRT), so a serial subtree allocates nothing.
//  - The two children of a split share rays, and a ray's closest hit must be shared by
//    both. Each ray therefore owns one 64-bit atomic key, (t as ordered bits) << 32 | prim,
//    which any task lowers with an atomic min. The lexicographic order of that key is the
//    tie rule (smaller t, then smaller id), so the final key is the minimum over all tested
//    pairs whatever the schedule: no merge step, no locks.
//  - A split that runs its children in parallel gives the far child its own filtered copy of
//    the rays (the near child permutes the parent's span meanwhile). A record's tfar is a
//    task-local bound for culling, refreshed from the shared key at every leaf.
//  - u and v are not stored during the trace: at the end each ray's winning triangle is
//    intersected once more with the same kernel, which reproduces t, u and v bit for bit.

#include <algorithm>
#include <atomic>
#include <bit>
#include <cassert>
#include <stdexcept>
#include <vector>

#include <tbb/enumerable_thread_specific.h>

#include "glint/dacrt.h"
#include "glint/moller_trumbore.h"
#include "glint/ray_box.h"
#include "task_sync.h"

namespace glint {

namespace {

/// A ray as the recursion moves it: 48 bytes, three 16-byte rows.
struct RayRecord {
    Vec3 origin;
    float tnear;
    Vec3 direction;
    float tfar;  // a bound on the closest hit so far (task-local; the key is authoritative)
    Vec3 inv_direction;
    std::uint32_t id;
};
static_assert(sizeof(RayRecord) == 48, "RayRecord: 3 x 16 bytes");

// Floats as unsigned integers in the same order (t is never NaN here; -0 was made +0).
std::uint32_t ordered_bits(float t) {
    const auto b = std::bit_cast<std::uint32_t>(t);
    return (b & 0x80000000u) ? ~b : (b | 0x80000000u);
}
float from_ordered_bits(std::uint32_t o) {
    return std::bit_cast<float>((o & 0x80000000u) ? (o & 0x7FFFFFFFu) : ~o);
}
std::uint64_t hit_key(float t, std::uint32_t prim) {
    return (std::uint64_t{ordered_bits(t)} << 32) | prim;
}

class ParallelDacrt {
public:
    ParallelDacrt(const FlatScene& scene, const DacrtOptions& options,
                  std::span<std::atomic<std::uint64_t>> keys, std::vector<Triangle>& triangles)
        : scene_(scene), options_(options), keys_(keys), triangles_(triangles) {}

    void recurse(std::size_t tri_begin, std::size_t tri_end, std::span<RayRecord> rays,
                 std::size_t depth) {
        DacrtStats& stats = stats_.local();
        stats.max_depth = std::max(stats.max_depth, depth);
        const std::size_t tri_count = tri_end - tri_begin;
        if (rays.empty() || tri_count == 0) return;
        if (rays.size() <= options_.leaf_max_rays || tri_count <= options_.leaf_max_triangles) {
            leaf(tri_begin, tri_end, rays, stats);
            return;
        }

        const Split split = choose_split(tri_begin, tri_end, depth);
        const int axis = split.axis;
        const std::size_t tri_mid = split.mid;
        Aabb left_box, right_box;
        for (std::size_t i = tri_begin; i < tri_mid; ++i) left_box.extend(triangles_[i].bounds);
        for (std::size_t i = tri_mid; i < tri_end; ++i) right_box.extend(triangles_[i].bounds);

        // Near child first, by the majority of the rays' directions along the split axis.
        std::size_t positive = 0;
        for (const RayRecord& r : rays) positive += r.direction[axis] >= 0 ? 1 : 0;
        const bool left_first = 2 * positive >= rays.size();
        const std::size_t near_begin = left_first ? tri_begin : tri_mid;
        const std::size_t near_end = left_first ? tri_mid : tri_end;
        const std::size_t far_begin = left_first ? tri_mid : tri_begin;
        const std::size_t far_end = left_first ? tri_end : tri_mid;
        const Aabb& near_box = left_first ? left_box : right_box;
        const Aabb& far_box = left_first ? right_box : left_box;

        const bool spawn = depth < options_.parallel_max_depth &&
                           rays.size() >= options_.parallel_min_rays &&
                           rays.size() * tri_count >= options_.parallel_min_work;
        if (!spawn) {
            recurse(near_begin, near_end, rays.first(filter(rays, near_box)), depth + 1);
            recurse(far_begin, far_end, rays.first(filter(rays, far_box)), depth + 1);
            return;
        }
        // Parallel: the far child traces its own copy while the near child permutes `rays`.
        std::vector<RayRecord> far_rays;
        const float far_margin = box_margin(far_box);
        std::copy_if(rays.begin(), rays.end(), std::back_inserter(far_rays),
                     [&](const RayRecord& r) { return overlaps(r, far_box, far_margin); });
        const std::size_t near_count = filter(rays, near_box);
        fork_join(
            [&] { recurse(near_begin, near_end, rays.first(near_count), depth + 1); },
            [&] { recurse(far_begin, far_end, std::span(far_rays), depth + 1); });
    }

    DacrtStats stats() const {
        DacrtStats total;
        for (const DacrtStats& s : stats_) {
            total.leaves += s.leaves;
            total.pair_tests += s.pair_tests;
            total.max_depth = std::max(total.max_depth, s.max_depth);
        }
        return total;
    }

private:
    struct Split {
        std::size_t mid;  // triangles [begin, mid) go left, [mid, end) right
        int axis;         // the axis that orders the children for near-first traversal
    };

    // Partitions the node's triangles in place and says where the halves meet.
    Split choose_split(std::size_t tri_begin, std::size_t tri_end, std::size_t depth) {
        const auto first = triangles_.begin();
        const auto begin = first + static_cast<std::ptrdiff_t>(tri_begin);
        const auto end = first + static_cast<std::ptrdiff_t>(tri_end);
        const std::size_t tri_count = tri_end - tri_begin;

        if (options_.isolate_large_triangles && depth < options_.isolate_max_depth) {
            Aabb node_box;
            for (auto it = begin; it != end; ++it) node_box.extend(it->bounds);
            const int axis = node_box.longest_axis();
            const float half = 0.5f * node_box.extent()[axis];
            const auto is_large = [&](const Triangle& t) {
                return t.bounds.hi[axis] - t.bounds.lo[axis] > half;
            };
            const auto large = static_cast<std::size_t>(std::count_if(begin, end, is_large));
            if (large > 0 && large <= tri_count / 8) {
                std::stable_partition(begin, end, [&](const Triangle& t) { return !is_large(t); });
                return {tri_end - large, axis};
            }
        }

        // The thesis: the median centroid on the longest axis of the centroid bounds.
        Aabb centroid_bounds;
        for (auto it = begin; it != end; ++it) centroid_bounds.extend(it->bounds.lo + it->bounds.hi);
        const int axis = centroid_bounds.longest_axis();
        const std::size_t mid = tri_begin + tri_count / 2;
        std::nth_element(begin, first + static_cast<std::ptrdiff_t>(mid), end,
                         [axis](const Triangle& a, const Triangle& b) {
                             return a.centroid2(axis) < b.centroid2(axis);
                         });
        return {mid, axis};
    }

    static bool overlaps(const RayRecord& r, const Aabb& box, float box_margin_value) {
        return ray_overlaps_box(r.origin, r.inv_direction, r.tnear, r.tfar, box,
                                box_margin_value + ray_margin(r.origin));
    }

    // Moves the rays that may hit inside `box` to the front; returns how many.
    static std::size_t filter(std::span<RayRecord> rays, const Aabb& box) {
        const float margin = box_margin(box);
        const auto middle = std::partition(rays.begin(), rays.end(), [&](const RayRecord& r) {
            return overlaps(r, box, margin);
        });
        return static_cast<std::size_t>(middle - rays.begin());
    }

    void leaf(std::size_t tri_begin, std::size_t tri_end, std::span<RayRecord> rays,
              DacrtStats& stats) {
        ++stats.leaves;
        stats.pair_tests += rays.size() * (tri_end - tri_begin);
        for (RayRecord& r : rays) {
            std::atomic<std::uint64_t>& key = keys_[r.id];
            std::uint64_t current = key.load(std::memory_order_relaxed);
            Hit best{static_cast<std::uint32_t>(current), from_ordered_bits(std::uint32_t(current >> 32))};
            const std::uint32_t before = best.prim;
            const float t_before = best.t;
            for (std::size_t i = tri_begin; i < tri_end; ++i) {
                const std::uint32_t id = triangles_[i].id;
                intersect_moller_trumbore(r.origin, r.direction, r.tnear, scene_.full[id], id, best);
            }
            if (best.prim != before || best.t != t_before) {
                // Atomic min: keep the smaller (t, prim) whatever another task wrote meanwhile.
                const std::uint64_t mine = hit_key(best.t, best.prim);
                while (mine < current &&
                       !key.compare_exchange_weak(current, mine, std::memory_order_relaxed)) {
                }
                current = std::min(current, mine);
            }
            r.tfar = from_ordered_bits(std::uint32_t(current >> 32));
        }
    }

    const FlatScene& scene_;
    const DacrtOptions& options_;
    std::span<std::atomic<std::uint64_t>> keys_;
    std::vector<Triangle>& triangles_;
    tbb::enumerable_thread_specific<DacrtStats> stats_;
};

}  // namespace

DacrtStats trace_dacrt(const FlatScene& scene, std::span<const Ray> rays, std::span<Hit> hits,
                       const DacrtOptions& options) {
    if (hits.size() != rays.size()) throw std::invalid_argument("trace_dacrt: size mismatch");
    if (rays.size() >= kMissPrim) throw std::invalid_argument("trace_dacrt: too many rays");

    // Keys start at (tfar, miss); untraceable rays never enter the recursion.
    std::vector<std::atomic<std::uint64_t>> keys(rays.size());
    std::vector<unsigned char> traceable(rays.size());
    parallel_for_index(rays.size(), [&](std::size_t i) {
        traceable[i] = ray_is_traceable(rays[i]) ? 1 : 0;
        keys[i].store(hit_key(traceable[i] ? rays[i].tfar + 0.0f : kInfinity, kMissPrim),
                      std::memory_order_relaxed);
    });
    std::vector<RayRecord> records;
    records.reserve(rays.size());
    for (std::size_t i = 0; i < rays.size(); ++i) {
        if (!traceable[i]) continue;
        const Ray& r = rays[i];
        const RaySlab slab = make_ray_slab(r);
        records.push_back({r.origin, r.tnear, r.direction, r.tfar, slab.inv_direction,
                           static_cast<std::uint32_t>(i)});
    }
    std::vector<Triangle> triangles = scene.triangles;

    ParallelDacrt tracer(scene, options, keys, triangles);
    tracer.recurse(0, triangles.size(), records, 0);

    // Reproduce t, u, v of each winner with the same kernel.
    parallel_for_index(rays.size(), [&](std::size_t i) {
        const std::uint64_t key = keys[i].load(std::memory_order_relaxed);
        const auto prim = static_cast<std::uint32_t>(key);
        Hit best;
        if (prim != kMissPrim) {
            best.t = rays[i].tfar;
            intersect_moller_trumbore(rays[i].origin, rays[i].direction, rays[i].tnear,
                                      scene.full[prim], prim, best);
            assert(best.prim == prim && best.t == from_ordered_bits(std::uint32_t(key >> 32)));
        }
        hits[i] = best.is_hit() ? best : Hit{};
    });
    return tracer.stats();
}

}  // namespace glint
