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
#include <mutex>
#include <stdexcept>
#include <vector>

#include <tbb/enumerable_thread_specific.h>

#include "glint/dacrt.h"
#include "glint/moller_trumbore.h"
#include "glint/ray_box.h"
#include "dacrt_split.h"
#include "simd/leaf_block.h"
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

/// A pool of ray buffers for the far children of parallel splits. A mutex, not per-thread
/// storage: a thread waiting in fork_join may run any other task meanwhile.
class RayBufferPool {
public:
    std::vector<RayRecord> acquire() {
        std::lock_guard lock(mutex_);
        if (free_.empty()) return {};
        std::vector<RayRecord> buffer = std::move(free_.back());
        free_.pop_back();
        return buffer;
    }
    void release(std::vector<RayRecord>&& buffer) {
        buffer.clear();  // keeps the capacity
        std::lock_guard lock(mutex_);
        free_.push_back(std::move(buffer));
    }

private:
    std::mutex mutex_;
    std::vector<std::vector<RayRecord>> free_;
};

}  // namespace

struct DacrtWorkspace::Buffers {
    std::unique_ptr<std::atomic<std::uint64_t>[]> keys;  // atomics cannot live in a vector that grows
    std::size_t key_capacity = 0;
    std::vector<RayRecord> records;
    std::vector<Triangle> triangles;
    RayBufferPool far_buffers;
    tbb::enumerable_thread_specific<simd::LeafBlock> leaf_blocks;  // per-thread leaf scratch

    std::span<std::atomic<std::uint64_t>> keys_for(std::size_t n) {
        if (n > key_capacity) {
            keys = std::make_unique<std::atomic<std::uint64_t>[]>(n);
            key_capacity = n;
        }
        return {keys.get(), n};
    }
};

DacrtWorkspace::DacrtWorkspace() : buffers_(std::make_unique<Buffers>()) {}
DacrtWorkspace::~DacrtWorkspace() = default;

namespace {

class ParallelDacrt {
public:
    ParallelDacrt(const FlatScene& scene, const DacrtOptions& options,
                  std::span<std::atomic<std::uint64_t>> keys, std::vector<Triangle>& triangles,
                  RayBufferPool& far_buffers,
                  tbb::enumerable_thread_specific<simd::LeafBlock>& leaf_blocks)
        : scene_(scene),
          options_(options),
          kernel_(simd::leaf_kernel(resolve_isa(options.isa))),
          keys_(keys),
          triangles_(triangles),
          splitter_(triangles, options),
          far_buffers_(far_buffers),
          leaf_blocks_(leaf_blocks) {}

    void recurse(std::size_t tri_begin, std::size_t tri_end, const NodeBounds& bounds,
                 std::span<RayRecord> rays, std::size_t depth) {
        DacrtStats& stats = stats_.local();
        stats.max_depth = std::max(stats.max_depth, depth);
        const std::size_t tri_count = tri_end - tri_begin;
        if (rays.empty() || tri_count == 0) return;
        if (rays.size() <= options_.leaf_max_rays || tri_count <= options_.leaf_max_triangles) {
            leaf(tri_begin, tri_end, rays, stats);
            return;
        }

        const TriangleSplitter::Split split = splitter_.choose(tri_begin, tri_end, bounds, depth);
        const int axis = split.axis;
        const std::size_t tri_mid = split.mid;

        // Near child first, by the majority of the rays' directions along the split axis.
        std::size_t positive = 0;
        for (const RayRecord& r : rays) positive += r.direction[axis] >= 0 ? 1 : 0;
        const bool left_first = 2 * positive >= rays.size();
        const std::size_t near_begin = left_first ? tri_begin : tri_mid;
        const std::size_t near_end = left_first ? tri_mid : tri_end;
        const std::size_t far_begin = left_first ? tri_mid : tri_begin;
        const std::size_t far_end = left_first ? tri_end : tri_mid;
        const NodeBounds& near_bounds = left_first ? split.left : split.right;
        const NodeBounds& far_bounds = left_first ? split.right : split.left;
        const Aabb& near_box = near_bounds.box;
        const Aabb& far_box = far_bounds.box;

        const bool spawn = depth < options_.parallel_max_depth &&
                           rays.size() >= options_.parallel_min_rays &&
                           rays.size() * tri_count >= options_.parallel_min_work;
        stats.box_tests += 2 * rays.size();  // near and far filter each scan the node's rays
        if (!spawn) {
            recurse(near_begin, near_end, near_bounds, rays.first(filter(rays, near_box)), depth + 1);
            recurse(far_begin, far_end, far_bounds, rays.first(filter(rays, far_box)), depth + 1);
            return;
        }
        // Parallel: the far child traces its own copy while the near child permutes `rays`.
        std::vector<RayRecord> far_rays = far_buffers_.acquire();
        const float far_margin = box_margin(far_box);
        std::copy_if(rays.begin(), rays.end(), std::back_inserter(far_rays),
                     [&](const RayRecord& r) { return overlaps(r, far_box, far_margin); });
        const std::size_t near_count = filter(rays, near_box);
        fork_join(
            [&] { recurse(near_begin, near_end, near_bounds, rays.first(near_count), depth + 1); },
            [&] { recurse(far_begin, far_end, far_bounds, std::span(far_rays), depth + 1); });
        far_buffers_.release(std::move(far_rays));
    }

    DacrtStats stats() const {
        DacrtStats total;
        for (const DacrtStats& s : stats_) {
            total.leaves += s.leaves;
            total.pair_tests += s.pair_tests;
            total.box_tests += s.box_tests;
            total.max_depth = std::max(total.max_depth, s.max_depth);
        }
        return total;
    }

private:
    std::span<Triangle> range(std::size_t begin, std::size_t end) {
        return std::span(triangles_).subspan(begin, end - begin);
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
        // The leaf's triangles as SoA, gathered once for all its rays (per-task scratch).
        simd::LeafBlock& block = leaf_blocks_.local();
        block.gather(scene_, range(tri_begin, tri_end));
        for (RayRecord& r : rays) {
            std::atomic<std::uint64_t>& key = keys_[r.id];
            std::uint64_t current = key.load(std::memory_order_relaxed);
            Hit best{static_cast<std::uint32_t>(current), from_ordered_bits(std::uint32_t(current >> 32))};
            const Hit before = best;
            kernel_(block, r.origin, r.direction, r.tnear, best);
            if (best.prim != before.prim || best.t != before.t) {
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
    const simd::LeafKernel kernel_;
    std::span<std::atomic<std::uint64_t>> keys_;
    std::vector<Triangle>& triangles_;
    TriangleSplitter splitter_;
    RayBufferPool& far_buffers_;
    tbb::enumerable_thread_specific<simd::LeafBlock>& leaf_blocks_;
    tbb::enumerable_thread_specific<DacrtStats> stats_;
};

}  // namespace

DacrtStats trace_dacrt(const FlatScene& scene, std::span<const Ray> rays, std::span<Hit> hits,
                       const DacrtOptions& options) {
    DacrtWorkspace workspace;
    return trace_dacrt(scene, rays, hits, options, workspace);
}

DacrtStats trace_dacrt(const FlatScene& scene, std::span<const Ray> rays, std::span<Hit> hits,
                       const DacrtOptions& options, DacrtWorkspace& workspace) {
    if (hits.size() != rays.size()) throw std::invalid_argument("trace_dacrt: size mismatch");
    if (rays.size() >= kMissPrim) throw std::invalid_argument("trace_dacrt: too many rays");
    if (!isa_supported(options.isa)) {
        throw std::invalid_argument("trace_dacrt: this CPU does not support " +
                                    std::string(to_string(options.isa)));
    }
    DacrtWorkspace::Buffers& buffers = *workspace.buffers_;

    // One key and one record per ray, written in parallel. Keys start at (tfar, miss). An
    // untraceable ray gets the empty interval [+inf, -inf], which no filter passes, so it
    // never reaches a leaf.
    const std::span<std::atomic<std::uint64_t>> keys = buffers.keys_for(rays.size());
    std::vector<RayRecord>& records = buffers.records;
    records.resize(rays.size());
    parallel_for_index(rays.size(), [&](std::size_t i) {
        const Ray& r = rays[i];
        const bool traceable = ray_is_traceable(r);
        keys[i].store(hit_key(traceable ? r.tfar + 0.0f : kInfinity, kMissPrim),
                      std::memory_order_relaxed);
        const RaySlab slab = make_ray_slab(r);
        records[i] = {r.origin,
                      traceable ? r.tnear : kInfinity,
                      r.direction,
                      traceable ? r.tfar : -kInfinity,
                      slab.inv_direction,
                      static_cast<std::uint32_t>(i)};
    });
    buffers.triangles.assign(scene.triangles.begin(), scene.triangles.end());
    std::vector<Triangle>& triangles = buffers.triangles;

    ParallelDacrt tracer(scene, options, keys, triangles, buffers.far_buffers, buffers.leaf_blocks);
    tracer.recurse(0, triangles.size(), bounds_of(triangles), records, 0);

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
