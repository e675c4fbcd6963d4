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
#include <optional>
#include <stdexcept>
#include <vector>

#include <tbb/enumerable_thread_specific.h>

#include "glint/dacrt.h"
#include "glint/moller_trumbore.h"
#include "glint/ray_box.h"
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

/// What a node knows of its triangles: their union box and the box of their centroids
/// (centroids scaled by 2, as Triangle::centroid2 gives them).
struct NodeBounds {
    Aabb box;
    Aabb centroids;
};

NodeBounds bounds_of(std::span<const Triangle> triangles) {
    NodeBounds b;
    for (const Triangle& t : triangles) {
        b.box.extend(t.bounds);
        b.centroids.extend(t.bounds.lo + t.bounds.hi);
    }
    return b;
}

class ParallelDacrt {
public:
    ParallelDacrt(const FlatScene& scene, const DacrtOptions& options,
                  std::span<std::atomic<std::uint64_t>> keys, std::vector<Triangle>& triangles,
                  RayBufferPool& far_buffers)
        : scene_(scene),
          options_(options),
          kernel_(simd::leaf_kernel(resolve_isa(options.isa))),
          keys_(keys),
          triangles_(triangles),
          far_buffers_(far_buffers) {}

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

        const Split split = choose_split(tri_begin, tri_end, bounds, depth);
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
    struct Split {
        std::size_t mid;  // triangles [begin, mid) go left, [mid, end) right
        int axis;         // the axis that orders the children for near-first traversal
        NodeBounds left, right;
    };

    std::span<Triangle> range(std::size_t begin, std::size_t end) {
        return std::span(triangles_).subspan(begin, end - begin);
    }

    // A split at `mid` of triangles already in place; the children's bounds by a pass each.
    Split split_at(std::size_t tri_begin, std::size_t mid, std::size_t tri_end, int axis) {
        return {mid, axis, bounds_of(range(tri_begin, mid)), bounds_of(range(mid, tri_end))};
    }

    // Partitions the node's triangles in place and says where the halves meet.
    Split choose_split(std::size_t tri_begin, std::size_t tri_end, const NodeBounds& bounds,
                       std::size_t depth) {
        const std::span<Triangle> tris = range(tri_begin, tri_end);
        const std::size_t count = tris.size();
        const int axis = bounds.centroids.longest_axis();
        const float lo = bounds.centroids.lo[axis];
        const float extent = bounds.centroids.hi[axis] - lo;
        const std::size_t mid = tri_begin + count / 2;
        const bool isolate = options_.isolate_large_triangles && depth < options_.isolate_max_depth;

        if (depth >= options_.balanced_below_depth) return split_at(tri_begin, mid, tri_end, axis);
        if (options_.split == DacrtSplit::binned_sah && extent > 0) {
            return split_binned_sah(tri_begin, tri_end, bounds, isolate, axis, lo, extent);
        }
        if (isolate) {
            if (auto split = split_large(tri_begin, tri_end, bounds, count_large(tris, bounds))) {
                return *split;
            }
        }
        if (!(extent > 0)) return split_at(tri_begin, mid, tri_end, axis);  // any split is as good
        std::nth_element(tris.begin(), tris.begin() + static_cast<std::ptrdiff_t>(count / 2),
                         tris.end(), [axis](const Triangle& a, const Triangle& b) {
                             return a.centroid2(axis) < b.centroid2(axis);
                         });
        return split_at(tri_begin, mid, tri_end, axis);
    }

    // "Large": spans over half the node's box on the box's longest axis.
    struct LargeTest {
        int axis;
        float half;
        bool operator()(const Triangle& t) const { return t.bounds.hi[axis] - t.bounds.lo[axis] > half; }
    };
    static LargeTest large_test(const NodeBounds& bounds) {
        const int axis = bounds.box.longest_axis();
        return {axis, 0.5f * bounds.box.extent()[axis]};
    }
    static std::size_t count_large(std::span<const Triangle> tris, const NodeBounds& bounds) {
        return static_cast<std::size_t>(std::count_if(tris.begin(), tris.end(), large_test(bounds)));
    }

    // Splits the large triangles off when they are few (at most 1/8); nothing otherwise.
    std::optional<Split> split_large(std::size_t tri_begin, std::size_t tri_end,
                                     const NodeBounds& bounds, std::size_t large) {
        if (large == 0 || large > (tri_end - tri_begin) / 8) return std::nullopt;
        const LargeTest is_large = large_test(bounds);
        const std::span<Triangle> tris = range(tri_begin, tri_end);
        std::stable_partition(tris.begin(), tris.end(), [&](const Triangle& t) { return !is_large(t); });
        return split_at(tri_begin, tri_end - large, tri_end, is_large.axis);
    }

    // One pass bins the triangles (and counts the large ones); a second partitions them.
    Split split_binned_sah(std::size_t tri_begin, std::size_t tri_end, const NodeBounds& bounds,
                           bool isolate, int axis, float lo, float extent) {
        constexpr int kBins = 16;
        struct Bin {
            NodeBounds bounds;
            std::size_t count = 0;
        };
        Bin bins[kBins];
        const float scale = static_cast<float>(kBins) / extent;
        const auto bin_of = [&](const Triangle& t) {
            const int b = static_cast<int>((t.centroid2(axis) - lo) * scale);
            return b < 0 ? 0 : (b >= kBins ? kBins - 1 : b);
        };
        const LargeTest is_large = large_test(bounds);
        std::size_t large = 0;
        const std::span<Triangle> tris = range(tri_begin, tri_end);
        for (const Triangle& t : tris) {
            Bin& bin = bins[bin_of(t)];
            ++bin.count;
            bin.bounds.box.extend(t.bounds);
            bin.bounds.centroids.extend(t.bounds.lo + t.bounds.hi);
            large += is_large(t) ? 1 : 0;
        }
        if (isolate) {
            if (auto split = split_large(tri_begin, tri_end, bounds, large)) return *split;
        }

        // Sweep: cost of cutting before bin s = half-area x count on each side.
        const auto half_area = [](const Aabb& b) {
            const Vec3 e = b.extent();
            return e.x * e.y + e.y * e.z + e.z * e.x;
        };
        float right_cost[kBins] = {};
        Aabb right;
        std::size_t right_count = 0;
        for (int s = kBins - 1; s > 0; --s) {
            right.extend(bins[s].bounds.box);
            right_count += bins[s].count;
            right_cost[s] = right_count ? half_area(right) * static_cast<float>(right_count) : 0;
        }
        Aabb left;
        std::size_t left_count = 0, best_left_count = 0;
        int best = 0;
        float best_cost = kInfinity;
        for (int s = 1; s < kBins; ++s) {
            left.extend(bins[s - 1].bounds.box);
            left_count += bins[s - 1].count;
            if (left_count == 0 || left_count == tris.size()) continue;
            const float cost = half_area(left) * static_cast<float>(left_count) + right_cost[s];
            if (cost < best_cost) {
                best_cost = cost;
                best = s;
                best_left_count = left_count;
            }
        }
        if (best == 0) return split_at(tri_begin, tri_begin + tris.size() / 2, tri_end, axis);

        std::partition(tris.begin(), tris.end(), [&](const Triangle& t) { return bin_of(t) < best; });
        Split split{tri_begin + best_left_count, axis, {}, {}};
        for (int b = 0; b < kBins; ++b) {
            NodeBounds& side = b < best ? split.left : split.right;
            side.box.extend(bins[b].bounds.box);
            side.centroids.extend(bins[b].bounds.centroids);
        }
        return split;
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
        simd::LeafBlock& block = blocks_.local();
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
    RayBufferPool& far_buffers_;
    tbb::enumerable_thread_specific<DacrtStats> stats_;
    tbb::enumerable_thread_specific<simd::LeafBlock> blocks_;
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
    DacrtWorkspace::Buffers& buffers = workspace.buffers();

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

    ParallelDacrt tracer(scene, options, keys, triangles, buffers.far_buffers);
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
