// The task-parallel divide-and-conquer tracer.
//
// Design (docs/tracer.md has the measured trade-offs):
//  - Rays move as a structure-of-arrays stream of 32-byte records (simd/ray_stream.h). A
//    node partitions its stream in place for the near child with the SIMD filter, recurses,
//    then partitions the same stream for the far child (each child re-filters the parent's
//    rays, as in Mora's DACRT), so such a subtree allocates nothing. A record has no
//    tnear: the filters cull from the least tnear of the trace, and the leaves test each
//    ray's own (simd::RayStarts).
//  - The two children of a split share rays, and a ray's closest hit must be shared by
//    both. Each ray therefore owns one 64-bit key, (t as ordered bits) << 32 | prim, which
//    any task lowers to the min of it and its own. The lexicographic order of that key is
//    the tie rule (smaller t, then smaller id), so the final key is the minimum over all
//    tested pairs whatever the schedule: no merge step. A leaf lowers its keys with plain
//    loads and stores while it holds the lock of their stripe of ray ids (key_stripes.h):
//    a leaf's rays are in id order, so that is a few locked instructions a leaf, not one a
//    ray as a compare-and-swap was.
//  - Where no other task can run (below the root, until a split forks), a child that is one
//    leaf of many rays (a room's large triangles, which the root splits off and every ray
//    tests) lowers its keys with no lock at all in a key window (key_window.h), while the
//    other child's tasks split their triangles and rays, which writes no key; the first of
//    them to reach a leaf has the window closed first, and the leaf goes on with stripes.
//    A leaf there that ends soon (fewer pairs than its sibling has triangles) runs first
//    instead, its rays in batches on every thread, each batch lowering its own rays' keys
//    plainly; then the sibling, with every thread: its first split is then shared, and no
//    CPU reads alone the triangles that another will write over after the fork.
//  - A split that runs its children in parallel filters for both in one pass and gives the
//    far child its own copy of its rays (the near child permutes the parent's stream
//    meanwhile), in a TaskScratch borrowed from a pool. Scratch belongs to tasks, not to
//    threads. The near child runs first; a far child that starts after it lowers its copy's
//    bounds to the shared keys. A record's tfar is otherwise a task-local bound for culling,
//    lowered from the shared key when a leaf finds its ray a hit.
//  - Where nothing reads a stream after its node (below splits that did not keep theirs),
//    a split that does not spawn also filters for both children in one pass and copies the
//    far child's rays, which it traces after the near child, their bounds lowered to the
//    keys: one pass over the rays instead of two. What a task holds copied is bounded
//    (DacrtOptions::serial_copy_factor); past that its splits partition in place.
//  - Near the root, where the other threads would wait for it, a large parallel split runs
//    in two passes over fixed chunks of rays, each pass in parallel (find_sides_in_chunks
//    and place_in_chunks), and gives the near child a copy too, unless it keeps every ray.
//    Its streams are the one-pass kernel's, bit for bit. Which splits do is set by each
//    node's share of the threads: halved at each fork, but kept whole by a child beside a
//    leaf that ends soon, whose thread is then free to help.
//  - Loading the rays into the stream and the keys, and turning the final keys into hits,
//    are per-ray passes in SIMD too (simd/ray_io_kernel.h): on dense rays of a small scene
//    they are a large part of the frame.
//  - u and v are not stored during the trace: at the end each ray's winning triangle is
//    intersected once more with the same arithmetic, which reproduces t, u and v bit for bit.
//    The leaves test moller_trumbore_candidate, and that last pass checks each winner's
//    point (hit_point_near_triangle); a ray whose winner fails is traced again by the serial
//    reference (docs/tracer.md, "Why pruning never changes an answer").

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <cassert>
#include <deque>
#include <mutex>
#include <stdexcept>
#include <vector>

#include "glint/dacrt.h"
#include "glint/ray_box.h"
#include "dacrt_split.h"
#include "dacrt_with_kernels.h"
#include "hit_key.h"
#include "key_stripes.h"
#include "key_window.h"
#include "simd/kernels.h"
#include "task_sync.h"

namespace glint {

namespace {

/// A leaf's closest hits so far, handed to the leaf kernel.
struct LeafScratch {
    std::vector<float> t, prim;

    simd::LeafBest best_for(std::size_t rays) {
        if (t.size() < rays + simd::kMaxLanes) {
            t.resize(rays + simd::kMaxLanes);
            prim.resize(rays + simd::kMaxLanes);
        }
        return {t.data(), prim.data()};
    }
};

/// Storage for the far child's rays of the splits that copy without spawning, in one task.
/// Such copies nest (each is released before its caller's) and only their task makes them,
/// so they form a stack of the task's own, with no lock. (Taken from the shared pool, at two
/// lock operations a split and 30,000 a frame of dragon-room:2's reflection rays, they made
/// the two threads of a frame wait on each other in the kernel.) A deque keeps each storage
/// in place as the stack grows, and they are kept from frame to frame.
class SerialCopies {
public:
    /// The top of the stack, held until this goes out of scope.
    class Held {
    public:
        explicit Held(SerialCopies& stack) : stack_(stack) {
            if (stack_.used_ == stack_.storage_.size()) stack_.storage_.emplace_back();
            storage_ = &stack_.storage_[stack_.used_++];
        }
        ~Held() { --stack_.used_; }
        Held(const Held&) = delete;
        Held& operator=(const Held&) = delete;

        simd::RayStream view(std::size_t n) { return storage_->view(n); }

    private:
        SerialCopies& stack_;
        simd::RayStreamStorage* storage_;
    };

private:
    std::deque<simd::RayStreamStorage> storage_;
    std::size_t used_ = 0;
};

/// What one task uses while it recurses serially: owned by the task, not by a thread (a
/// thread waiting in a fork may run any other task meanwhile), and handed down to the near
/// child of every split. The far child of a parallel split takes one from the pool (and a
/// split in chunks one more, for its near child's rays).
struct TaskScratch {
    simd::RayStreamStorage rays;       // a far child's own copy of its rays, or a near one's
    std::vector<std::uint32_t> sides;  // a split in chunks: what its first pass found
    simd::RayStreamStorage dropped;    // the rays a filter drops, while it runs
    LeafScratch leaf;
    DacrtStats stats;                  // this call's counters, summed at the end
    // The splits that copy the far child's rays without spawning hold at most
    // DacrtOptions::serial_copy_factor x task_rays rays copied at once: task_rays is the
    // stream of the task using this scratch when it started (the trace's rays at the root,
    // a child's at a spawning split).
    std::size_t task_rays = 0;
    std::size_t copies_held = 0;
    std::size_t depth = 0;             // the pool's free list it belongs to

    SerialCopies serial_copies;        // the far children's rays of its copying splits
};

/// Every task scratch of a workspace: the root's, and those the far children of parallel
/// splits borrow. A fresh multi-megabyte buffer costs first-touch page faults (a few
/// milliseconds, serialised in the kernel), so the pool must stop allocating after the first
/// frames even though the schedule, and with it which task borrows which scratch, differs
/// from frame to frame. Scratch is therefore kept per depth (streams at one depth have
/// similar sizes from frame to frame), with best fit on capacity within a depth, and
/// capacities are powers of two. A mutex guards the free lists; a split takes it twice.
class TaskScratchPool {
public:
    TaskScratch& root() { return root_; }

    /// Scratch for a far child at `depth` whose ray storage holds n rays if one is free,
    /// else the largest free one (to grow), else a new one.
    TaskScratch& acquire(std::size_t n, std::size_t depth) {
        std::lock_guard lock(mutex_);
        std::vector<TaskScratch*>& free = free_[std::min(depth, kDepths - 1)];
        if (free.empty()) {
            all_.push_back(std::make_unique<TaskScratch>());
            all_.back()->depth = std::min(depth, kDepths - 1);
            return *all_.back();
        }
        const auto capacity = [](const TaskScratch* t) { return t->rays.capacity(); };
        auto chosen = free.begin();
        for (auto it = free.begin(); it != free.end(); ++it) {
            const bool fits = capacity(*it) >= n, chosen_fits = capacity(*chosen) >= n;
            if ((fits && (!chosen_fits || capacity(*it) < capacity(*chosen))) ||
                (!fits && !chosen_fits && capacity(*it) > capacity(*chosen))) {
                chosen = it;
            }
        }
        TaskScratch& scratch = **chosen;
        free.erase(chosen);
        return scratch;
    }

    void release(TaskScratch& scratch) {
        std::lock_guard lock(mutex_);
        free_[scratch.depth].push_back(&scratch);
    }

    /// Between traces (no task running): zeroes every counter.
    void reset_stats() {
        root_.stats = {};
        for (const auto& s : all_) s->stats = {};
    }
    /// Between traces: the counters summed over every task.
    DacrtStats total_stats() const {
        DacrtStats total = root_.stats;
        for (const auto& s : all_) {
            total.leaves += s->stats.leaves;
            total.pair_tests += s->stats.pair_tests;
            total.box_tests += s->stats.box_tests;
            total.triangles_split += s->stats.triangles_split;
            total.max_depth = std::max(total.max_depth, s->stats.max_depth);
            total.chunked_splits += s->stats.chunked_splits;
            total.copied_splits += s->stats.copied_splits;
            total.most_copied = std::max(total.most_copied, s->stats.most_copied);
            total.window_leaves += s->stats.window_leaves;
            total.chunked_in_place += s->stats.chunked_in_place;
            total.leaves_on_every_thread += s->stats.leaves_on_every_thread;
        }
        return total;
    }

private:
    static constexpr std::size_t kDepths = 64;
    std::mutex mutex_;
    TaskScratch root_;
    std::vector<std::unique_ptr<TaskScratch>> all_;
    std::array<std::vector<TaskScratch*>, kDepths> free_;
};

}  // namespace

struct DacrtWorkspace::Buffers {
    std::unique_ptr<std::atomic<std::uint64_t>[]> keys;  // atomics cannot live in a vector that grows
    std::size_t key_capacity = 0;
    simd::RayStreamStorage records;
    std::vector<Triangle> triangles[2];  // the splitter's two arrays (dacrt_split.h)
    std::vector<std::uint32_t> redo;     // finish_hits' rays to trace again, by chunk
    TaskScratchPool scratch;
    KeyStripes stripes;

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
                  const simd::Kernels& kernels, simd::RayStarts starts,
                  std::span<std::atomic<std::uint64_t>> keys, DacrtWorkspace::Buffers& buffers)
        : scene_(scene),
          options_(options),
          kernels_(kernels),
          starts_(starts),
          lanes_(kernels.lanes),
          keys_(keys),
          splitter_(buffers.triangles[0], buffers.triangles[1], options, kernels_.triangles,
                    scene.triangles),
          pool_(buffers.scratch),
          stripes_(buffers.stripes),
          one_thread_(task_threads() == 1) {}

    /// The node's triangles are [tri_begin, tri_end) of the splitter's array `array`.
    /// `below_centre[axis]`: how many of the rays start below the centre of the node's box
    /// on that axis (simd::ordering_centre). `scratch` belongs to this
    /// task until it returns. `may_discard`: whether nothing reads the caller's stream after
    /// this node, so that the node may drop the rays neither child keeps; true only when
    /// every node above that shares the stream split it in one pass (see below). `alone`:
    /// whether no other task can run meanwhile (no split above forked). `share`: how many
    /// threads the node's subtree may have at once (all at the root; see the fork below). A
    /// node whose share is more than one thread splits its triangles and rays in parallel
    /// chunks, so that the others need not wait for it. A split that does not fork gives
    /// both children its whole share: they run one after the other.
    void recurse(std::size_t tri_begin, std::size_t tri_end, int array, const NodeBounds& bounds,
                 simd::RayStream rays, const simd::BelowCentre& below_centre,
                 std::size_t depth, TaskScratch& scratch, bool may_discard, bool alone,
                 std::size_t share) {
        DacrtStats& stats = scratch.stats;
        stats.max_depth = std::max(stats.max_depth, depth);
        const std::size_t tri_count = tri_end - tri_begin;
        if (rays.size == 0 || tri_count == 0) return;
        if (is_leaf(rays.size, tri_count)) {
            leaf(splitter_.leaf_range(array, tri_begin, tri_end), rays, scratch,
                 /*plain_keys=*/false);
            return;
        }

        const TriangleSplitter::Split split =
            splitter_.choose(tri_begin, tri_end, array, bounds, depth, share > 1);
        const int axis = split.axis;
        const std::size_t tri_mid = split.mid;

        // Near child first: the lower one if at least half the rays start below the node's
        // centre on the split axis. (The rays' directions, the thesis's rule, order the
        // children worse for rays that start among the triangles: on the full dragon's
        // reflection and diffuse rays they gave 8% more pair tests.)
        const bool left_first = 2 * below_centre[axis] >= rays.size;
        const NodeBounds& near_bounds = left_first ? split.left : split.right;
        const NodeBounds& far_bounds = left_first ? split.right : split.left;
        const Aabb near_box = scene_.grid.world_box(near_bounds.box);
        const Aabb far_box = scene_.grid.world_box(far_bounds.box);
        const std::size_t near_begin = left_first ? tri_begin : tri_mid;
        const std::size_t near_end = left_first ? tri_mid : tri_end;
        const std::size_t far_begin = left_first ? tri_mid : tri_begin;
        const std::size_t far_end = left_first ? tri_end : tri_mid;
        const auto near_child = [&](simd::RayStream stream, const simd::FilterResult& kept,
                                    TaskScratch& task, bool discard, bool child_alone,
                                    std::size_t child_share) {
            recurse(near_begin, near_end, split.array, near_bounds, stream.first(kept.count),
                    kept.below_centre, depth + 1, task, discard, child_alone, child_share);
        };
        const auto far_child = [&](simd::RayStream stream, const simd::FilterResult& kept,
                                   TaskScratch& task, bool discard, bool child_alone,
                                   std::size_t child_share) {
            recurse(far_begin, far_end, split.array, far_bounds, stream.first(kept.count),
                    kept.below_centre, depth + 1, task, discard, child_alone, child_share);
        };

        const bool spawn = may_discard && depth < options_.parallel_max_depth &&
                           rays.size >= options_.parallel_min_rays &&
                           rays.size * tri_count >= options_.parallel_min_work;
        stats.triangles_split += tri_count;
        stats.box_tests += 2 * rays.size;  // the near and the far filter each test every ray
        if (!spawn && may_discard &&
            scratch.copies_held + rays.size <= options_.serial_copy_factor * scratch.task_rays) {
            // One pass for both children, as a spawning split does, and a copy of the far
            // child's rays, which it traces after the near child, its bounds lowered to the
            // keys first: the near child's hits cull it one level later than in place.
            SerialCopies::Held far_storage(scratch.serial_copies);
            const simd::RayStream far_rays = far_storage.view(rays.size);
            const simd::SplitResult filtered =
                kernels_.split(rays, starts_.floor, near_box, box_margin(near_box), far_box,
                               box_margin(far_box), far_rays);
            scratch.copies_held += rays.size;
            ++stats.copied_splits;
            stats.most_copied = std::max(stats.most_copied, scratch.copies_held);
            near_child(rays, filtered.near, scratch, true, alone, share);
            lower_tfar_to_keys(far_rays.first(filtered.far.count));
            far_child(far_rays, filtered.far, scratch, true, alone, share);
            scratch.copies_held -= rays.size;
            return;
        }
        if (!spawn) {
            // The far child re-filters the same stream after the near child, whose hits then
            // cull its rays; so the near child's filter must keep every ray (in the stream's
            // tail), and nothing below may discard them.
            const simd::RayStream dropped = scratch.dropped.view(rays.size);
            const simd::FilterResult near =
                kernels_.partition(rays, starts_.floor, near_box, box_margin(near_box), dropped);
            near_child(rays, near, scratch, false, alone, share);
            const simd::FilterResult far =
                kernels_.partition(rays, starts_.floor, far_box, box_margin(far_box), dropped);
            far_child(rays, far, scratch, false, alone, share);
            return;
        }
        // Parallel: one pass filters for both children; the far child traces its own copy
        // while the near child permutes `rays`. Nothing reads this stream afterwards (every
        // node above that shares it split it in one pass too), so the rays neither child
        // keeps are dropped. A large split near the root, where the other threads would wait
        // for it, runs in parallel chunks instead and copies the near child's rays out too,
        // unless that child keeps every ray.
        TaskScratch& far_scratch = pool_.acquire(rays.size, depth);
        TaskScratch* near_scratch = nullptr;
        simd::RayStream near_rays = rays, far_rays;
        simd::SplitResult filtered;
        if (share > 1 && rays.size >= options_.parallel_split_min_rays) {
            ++stats.chunked_splits;
            const ChunkCounts counts = find_sides_in_chunks(rays, near_box, far_box,
                                                            far_scratch.sides);
            filtered = counts.total;
            // A child that keeps every ray keeps them in the stream's order, so it traces
            // the stream itself instead of a copy: at the root of a room, the near child
            // of its large triangles, which every ray passes (a 2-thread frame of the full
            // dragon's primary rays then writes 29 MB less). If both keep every ray, the
            // far child gets the copy.
            const bool near_in_place = filtered.near.count == rays.size;
            const bool far_in_place = !near_in_place && filtered.far.count == rays.size;
            stats.chunked_in_place += near_in_place || far_in_place ? 1 : 0;
            if (!near_in_place) {
                near_scratch = &pool_.acquire(rays.size, depth);
                near_rays = near_scratch->rays.view(rays.size);
            }
            far_rays = far_in_place ? rays : far_scratch.rays.view(rays.size);
            place_in_chunks(rays, counts, far_scratch.sides,
                            near_in_place ? simd::RayStream{} : near_rays,
                            far_in_place ? simd::RayStream{} : far_rays);
        } else {
            far_rays = far_scratch.rays.view(rays.size);
            filtered = kernels_.split(rays, starts_.floor, near_box, box_margin(near_box),
                                      far_box, box_margin(far_box), far_rays);
        }
        // Each child starts a task (TaskScratch::task_rays). No split above this one copied
        // serially (a node that does not spawn has no descendant that does), so neither
        // task holds copies yet.
        assert(scratch.copies_held == 0 && far_scratch.copies_held == 0);
        scratch.task_rays = filtered.near.count;
        far_scratch.task_rays = filtered.far.count;
        const std::size_t near_tris = near_end - near_begin, far_tris = far_end - far_begin;
        // A child that is a leaf which ends soon, where no other task runs and other threads
        // may help (at the root of a room with many triangles: its large ones), runs first,
        // its rays in batches on every thread, and then the other child with the whole
        // share, still alone (docs/tracer.md, "A short leaf on every thread").
        if (alone && share > 1) {
            const bool near_short = leaf_that_ends_soon(filtered.near.count, near_tris, far_tris);
            const bool far_short =
                !near_short && leaf_that_ends_soon(filtered.far.count, far_tris, near_tris);
            if (near_short || far_short) {
                ++stats.leaves_on_every_thread;
                if (near_short) {
                    leaf_on_every_thread(splitter_.leaf_range(split.array, near_begin, near_end),
                                         near_rays.first(filtered.near.count), depth + 1);
                    // As in a serial node, the near child's hits cull the far child's copy.
                    lower_tfar_to_keys_in_chunks(far_rays.first(filtered.far.count));
                    far_child(far_rays, filtered.far, far_scratch, true, true, share);
                } else {
                    leaf_on_every_thread(splitter_.leaf_range(split.array, far_begin, far_end),
                                         far_rays.first(filtered.far.count), depth + 1);
                    near_child(near_rays, filtered.near, scratch, true, true, share);
                }
                pool_.release(far_scratch);
                if (near_scratch) pool_.release(*near_scratch);
                return;
            }
        }
        // A child that is one leaf of many rays, where no other task runs (at the root: the
        // large triangles of a room, which every ray tests), lowers its keys plainly in a
        // key window (key_window.h) until the other child's tasks write keys too.
        const bool near_in_window = alone && window_leaf(filtered.near.count, near_tris);
        const bool far_in_window =
            alone && !near_in_window && window_leaf(filtered.far.count, far_tris);
        if (near_in_window || far_in_window) {
            ++stats.window_leaves;
            key_window_.open();
        }
        // The children's shares of the threads: half each, but a child whose sibling is a
        // leaf that ends soon (here, beside other tasks; alone, the leaf ran first above)
        // keeps the whole share, since the thread that takes that leaf is then free to help
        // it (docs/tracer.md, "A child beside a short leaf").
        const std::size_t near_share =
            leaf_that_ends_soon(filtered.far.count, far_tris, near_tris) ? share : (share + 1) / 2;
        const std::size_t far_share =
            leaf_that_ends_soon(filtered.near.count, near_tris, far_tris) ? share : share / 2;
        // The far child's copy was filtered before the near child found any hit. If it starts
        // after the near child is done (on this thread, unless another took it at once), its
        // bounds are lowered to the keys first, so that the near child's hits cull it as in
        // a serial node. A key's t is the ray's tfar or a hit some pair gives, never nearer
        // than the closest hit, so the flag only decides how much is culled, never what is
        // found.
        std::atomic<bool> near_done{false};
        fork_join(
            [&] {
                if (near_in_window) {
                    leaf_in_window(splitter_.leaf_range(split.array, near_begin, near_end),
                                   near_rays.first(filtered.near.count), scratch, depth + 1);
                } else {
                    near_child(near_rays, filtered.near, scratch, true, false, near_share);
                }
                near_done.store(true, std::memory_order_relaxed);
            },
            [&] {
                if (near_done.load(std::memory_order_relaxed)) {
                    lower_tfar_to_keys(far_rays.first(filtered.far.count));
                }
                if (far_in_window) {
                    leaf_in_window(splitter_.leaf_range(split.array, far_begin, far_end),
                                   far_rays.first(filtered.far.count), far_scratch, depth + 1);
                } else {
                    far_child(far_rays, filtered.far, far_scratch, true, false, far_share);
                }
            });
        pool_.release(far_scratch);
        if (near_scratch) pool_.release(*near_scratch);
    }

private:
    // A split in chunks: a split of many rays in two passes over fixed chunks of kSplitChunk
    // rays, each pass in parallel (kernels.h), whose streams are the split kernel's, bit for
    // bit. The first finds each chunk's sides and counts, from which the second places each
    // chunk's rays where the one-pass kernel puts them, into a copy for each child that
    // does not keep every ray.

    /// What the first pass found: the split's counts and each chunk's.
    struct ChunkCounts {
        simd::SplitResult total;
        std::vector<simd::SplitResult> found;  // by chunk
    };

    /// The first pass: each chunk's sides into `sides`, and the counts.
    ChunkCounts find_sides_in_chunks(simd::RayStream rays, const Aabb& near_box,
                                    const Aabb& far_box,
                                    std::vector<std::uint32_t>& sides) const {
        static_assert(kSplitChunk % simd::kMaxLanes == 0, "a chunk starts a block");
        const std::size_t chunks = chunk_count(rays.size);
        const std::size_t words_per_chunk = kSplitChunk / lanes_;
        if (sides.size() < chunks * words_per_chunk) sides.resize(chunks * words_per_chunk);
        ChunkCounts result{{}, std::vector<simd::SplitResult>(chunks)};
        for_each_chunk(rays.size, [&](std::size_t c, std::size_t begin, std::size_t end) {
            result.found[c] = kernels_.split_sides(
                rays, begin, end, starts_.floor, near_box, box_margin(near_box), far_box,
                box_margin(far_box), sides.data() + c * words_per_chunk);
        });
        for (const simd::SplitResult& chunk : result.found) {
            result.total.near += chunk.near;
            result.total.far += chunk.far;
        }
        return result;
    }

    /// The second pass: copies the near rays to `near_out` and the far ones to `far_out`,
    /// by the `sides` that the first pass found; a side given no stream is not copied.
    void place_in_chunks(simd::RayStream rays, const ChunkCounts& counts,
                         const std::vector<std::uint32_t>& sides, simd::RayStream near_out,
                         simd::RayStream far_out) const {
        const std::size_t chunks = counts.found.size();
        const std::size_t words_per_chunk = kSplitChunk / lanes_;
        std::vector<simd::SplitPlace> places(chunks);
        simd::place_chunks(counts.found, near_out, far_out, places);
        for_each_chunk(rays.size, [&](std::size_t c, std::size_t begin, std::size_t end) {
            kernels_.split_place(rays, begin, end, sides.data() + c * words_per_chunk,
                                 places[c]);
        });
    }

    static std::size_t chunk_count(std::size_t rays) {
        return (rays + kSplitChunk - 1) / kSplitChunk;
    }
    /// The rays [begin, end) of chunk c of a split of `rays` rays.
    static std::pair<std::size_t, std::size_t> chunk_range(std::size_t c, std::size_t rays) {
        return {c * kSplitChunk, std::min(rays, (c + 1) * kSplitChunk)};
    }
    /// body(c, begin, end) for every chunk c of `rays` rays, [begin, end) its rays, in
    /// parallel: the chunks are fixed, whatever the thread count.
    template <typename Body>
    static void for_each_chunk(std::size_t rays, Body&& body) {
        parallel_for_index(chunk_count(rays), [&](std::size_t c) {
            const auto [begin, end] = chunk_range(c, rays);
            body(c, begin, end);
        }, 1);
    }

    /// Whether a node of this many rays and triangles is a leaf: the thesis's rule, or the
    /// cost rule below.
    bool is_leaf(std::size_t rays, std::size_t triangles) const {
        return rays <= options_.leaf_max_rays || triangles <= options_.leaf_max_triangles ||
               cheaper_as_leaf(rays, triangles);
    }

    // The cost rule of DacrtOptions::leaf_cost_ratio, scaled to the leaf's width.
    bool cheaper_as_leaf(std::size_t rays, std::size_t triangles) const {
        const auto log2_triangles = static_cast<std::size_t>(std::bit_width(triangles));
        return rays * triangles <
                   std::min(options_.leaf_cost_max_work, options_.parallel_min_work) &&
               16 * 16 * rays <=
                   options_.leaf_cost_ratio * lanes_ * lanes_ * log2_triangles;
    }

    /// Whether a leaf of this many rays and triangles wastes fewer lanes with its triangles
    /// in the lanes than with its rays there: ray blocks x triangles against rays x
    /// triangle blocks, plus a block's worth a ray for the reduction of its lanes. Leaves by
    /// cost have few rays for many triangles (on the full dragon's reflection rays, with
    /// AVX2, the better orientation of each leaf tests 12% fewer blocks).
    bool triangles_in_lanes(std::size_t rays, std::size_t triangles) const {
        const std::size_t w = lanes_;
        return rays * ((triangles + w - 1) / w + 1) < (rays + w - 1) / w * triangles;
    }

    /// Lowers each record's tfar to the t of its ray's key: the closest hit found so far by
    /// any task.
    void lower_tfar_to_keys(simd::RayStream rays) const {
        float* const tfar = rays.fields[simd::tfar];
        for (std::size_t i = 0; i < rays.size; ++i) {
            const float t = t_of_key(keys_[rays.ray_id(i)].load(std::memory_order_relaxed));
            tfar[i] = std::min(tfar[i], t);
        }
    }

    /// lower_tfar_to_keys in parallel chunks of kSplitChunk rays.
    void lower_tfar_to_keys_in_chunks(simd::RayStream rays) const {
        for_each_chunk(rays.size, [&](std::size_t, std::size_t begin, std::size_t end) {
            lower_tfar_to_keys(rays.part(begin, end));
        });
    }

    /// Whether a child of `rays` rays and `triangles` triangles is a leaf that ends before its
    /// sibling of `sibling_triangles` triangles has split them: one that tests fewer pairs.
    bool leaf_that_ends_soon(std::size_t rays, std::size_t triangles,
                             std::size_t sibling_triangles) const {
        return is_leaf(rays, triangles) && rays * triangles < sibling_triangles;
    }

    /// Whether a child of `rays` rays and `triangles` triangles is one leaf with rays enough
    /// for a key window (DacrtOptions::window_min_rays).
    bool window_leaf(std::size_t rays, std::size_t triangles) const {
        return !one_thread_ && rays >= options_.window_min_rays && is_leaf(rays, triangles);
    }

    /// The leaf that owns key_window_, at `depth`: its rays in batches of kSplitChunk, each
    /// lowering its keys with no lock while the window stays open, under stripes after.
    void leaf_in_window(std::span<const Triangle> triangles, simd::RayStream rays,
                        TaskScratch& scratch, std::size_t depth) {
        scratch.stats.max_depth = std::max(scratch.stats.max_depth, depth);
        KeyWindow::Owner owner(key_window_);
        for (std::size_t c = 0; c < chunk_count(rays.size); ++c) {
            const auto [begin, end] = chunk_range(c, rays.size);
            leaf(triangles, rays.part(begin, end), scratch, owner.plain());
        }
    }

    /// A leaf at `depth` where no other task runs, its rays in batches of kSplitChunk on
    /// every thread: each batch lowers its own rays' keys, with no lock.
    void leaf_on_every_thread(std::span<const Triangle> triangles, simd::RayStream rays,
                              std::size_t depth) {
        for_each_chunk(rays.size, [&](std::size_t, std::size_t begin, std::size_t end) {
            TaskScratch& batch_scratch = pool_.acquire(0, depth);
            batch_scratch.stats.max_depth = std::max(batch_scratch.stats.max_depth, depth);
            leaf(triangles, rays.part(begin, end), batch_scratch, /*plain_keys=*/true);
            pool_.release(batch_scratch);
        });
    }

    /// `plain_keys`: whether no other task can write these rays' keys meanwhile.
    void leaf(std::span<const Triangle> triangles, simd::RayStream rays, TaskScratch& scratch,
              bool plain_keys) {
        ++scratch.stats.leaves;
        scratch.stats.pair_tests += rays.size * triangles.size();
        // The kernel starts from the record's bound, not the shared key: a candidate it keeps
        // at t == tfar with a larger id than the key's is then rejected by the min, so
        // only rays that found a candidate touch their key.
        const simd::LeafBest best = scratch.leaf.best_for(rays.size);
        float* const tfar = rays.fields[simd::tfar];
        std::copy_n(tfar, rays.size, best.t);
        std::fill_n(best.prim, rays.size, std::bit_cast<float>(kMissPrim));
        const simd::LeafKernel kernel = triangles_in_lanes(rays.size, triangles.size())
                                            ? kernels_.leaf_triangle_lanes
                                            : kernels_.leaf;
        kernel(rays, starts_, triangles, scene_.intersect.data(), scene_.prims.data(), best);
        const bool plain = one_thread_ || plain_keys;
        if (!plain) key_window_.wait_until_closed();
        // Min: keep the smaller (t, prim). Where another task may write the key meanwhile,
        // it is lowered under its stripe's lock (key_stripes.h); where none can (one thread,
        // or a key window), without.
        KeyStripes::Holder stripe(stripes_);
        for (std::size_t i = 0; i < rays.size; ++i) {
            const auto prim = std::bit_cast<std::uint32_t>(best.prim[i]);
            if (prim == kMissPrim) continue;
            const std::uint32_t id = rays.ray_id(i);
            if (!plain) stripe.hold_stripe_of(id);
            std::atomic<std::uint64_t>& key = keys_[id];
            const std::uint64_t mine = hit_key(best.t[i], prim);
            const std::uint64_t current = key.load(std::memory_order_relaxed);
            if (mine < current) key.store(mine, std::memory_order_relaxed);
            tfar[i] = from_ordered_bits(std::uint32_t(std::min(current, mine) >> 32));
        }
    }

    const FlatScene& scene_;
    const DacrtOptions& options_;
    const simd::Kernels kernels_;
    const simd::RayStarts starts_;
    const std::size_t lanes_;
    std::span<std::atomic<std::uint64_t>> keys_;
    TriangleSplitter splitter_;
    TaskScratchPool& pool_;
    KeyStripes& stripes_;
    const bool one_thread_;  // no other task can run while one does
    KeyWindow key_window_;

    static constexpr std::size_t kSplitChunk = 8192;  // rays: fixed, like every work split
};

/// Traces rays[i] again for every index i of `redo` with the serial reference, whose leaves
/// make the whole test, and writes their hits.
void retrace_with_whole_test(const FlatScene& scene, std::span<const Ray> rays,
                             std::span<Hit> hits, std::span<const std::uint32_t> redo) {
    if (redo.empty()) return;
    std::vector<Ray> again;
    again.reserve(redo.size());
    for (const std::uint32_t i : redo) again.push_back(rays[i]);
    std::vector<Hit> found(again.size());
    trace_dacrt_reference(scene, again, found);
    for (std::size_t k = 0; k < redo.size(); ++k) hits[redo[k]] = found[k];
}

}  // namespace

DacrtStats trace_dacrt(const FlatScene& scene, std::span<const Ray> rays, std::span<Hit> hits,
                       const DacrtOptions& options) {
    DacrtWorkspace workspace;
    return trace_dacrt(scene, rays, hits, options, workspace);
}

DacrtStats trace_dacrt(const FlatScene& scene, std::span<const Ray> rays, std::span<Hit> hits,
                       const DacrtOptions& options, DacrtWorkspace& workspace) {
    if (!isa_supported(options.isa)) {
        throw std::invalid_argument("trace_dacrt: this CPU does not support " +
                                    std::string(to_string(options.isa)));
    }
    return trace_dacrt_with(scene, rays, hits, options, workspace,
                            simd::kernels(resolve_isa(options.isa)));
}

DacrtStats trace_dacrt_with(const FlatScene& scene, std::span<const Ray> rays,
                            std::span<Hit> hits, const DacrtOptions& options,
                            DacrtWorkspace& workspace, const simd::Kernels& kernels) {
    if (hits.size() != rays.size()) throw std::invalid_argument("trace_dacrt: size mismatch");
    if (rays.size() >= kMissPrim) throw std::invalid_argument("trace_dacrt: too many rays");
    if (!scene.tables_agree()) {
        throw std::invalid_argument("trace_dacrt: the scene's record tables differ in size");
    }
    DacrtWorkspace::Buffers& buffers = *workspace.buffers_;

    // The root's bounds first: the rays are counted against its centre. The root is the
    // scene's triangles where they are (TriangleSplitter::kSource): its split writes them
    // into the splitter's arrays, not a copy made first.
    const NodeBounds root_bounds = bounds_in_chunks(scene.triangles, kernels.triangles);
    const Vec3 root_centre = simd::ordering_centre(scene.grid.world_box(root_bounds.box));

    // One key and one record per ray, written in parallel chunks, each of which also counts
    // its rays below the root's centre and bounds their tnear (integer sums and minima: the
    // same for any schedule).
    const std::span<std::atomic<std::uint64_t>> keys = buffers.keys_for(rays.size());
    const simd::RayStream records = buffers.records.view(rays.size());
    constexpr std::size_t kChunk = 8192;
    static_assert(kChunk % simd::kMaxLanes == 0, "load_rays stores whole vectors");
    const std::size_t chunks = (rays.size() + kChunk - 1) / kChunk;
    std::vector<simd::LoadedRays> chunk_loaded(chunks);
    parallel_for_index(chunks, [&](std::size_t c) {
        chunk_loaded[c] = kernels.load_rays(rays, c * kChunk,
                                            std::min(rays.size(), (c + 1) * kChunk),
                                            root_centre, records, keys.data());
    }, 1);
    simd::LoadedRays loaded;
    for (const simd::LoadedRays& chunk : chunk_loaded) {
        for (int axis = 0; axis < 3; ++axis) loaded.below_centre[axis] += chunk.below_centre[axis];
        loaded.least_tnear = std::min(loaded.least_tnear, chunk.least_tnear);
        loaded.greatest_tnear = std::max(loaded.greatest_tnear, chunk.greatest_tnear);
    }
    buffers.stripes.reset(rays.size());
    ParallelDacrt tracer(
        scene, options, kernels,
        simd::RayStarts::of(rays, loaded.least_tnear, loaded.greatest_tnear), keys, buffers);
    buffers.triangles[0].resize(scene.triangles.size());
    buffers.triangles[1].resize(scene.triangles.size());

    buffers.scratch.reset_stats();
    TaskScratch& root = buffers.scratch.root();
    root.task_rays = rays.size();
    root.copies_held = 0;
    tracer.recurse(0, scene.triangles.size(), TriangleSplitter::kSource, root_bounds, records,
                   loaded.below_centre, 0, root, true, true,
                   static_cast<std::size_t>(std::max(task_threads(), 1)));

    // The winners' tables are asked for ahead where they outgrow a CPU's 1 MB L2: on
    // dragon-room:2 and the full dragon (7 and 31 MB of IntersectTriangle records) that made
    // the traces 2-6% faster at one thread and at two, on dragon-room:4 (0.4 MB) its primary
    // rays' traces 2-3% slower (docs/performance.md, "Winners asked for ahead").
    constexpr std::size_t kPrefetchWinnersFrom = std::size_t{1} << 15;  // triangles: 1.2 MB
    const bool prefetch_winners = scene.size() >= kPrefetchWinnersFrom;

    // Reproduce t, u, v of each winner with the same arithmetic, and find the winners that
    // are no hits: the leaves test moller_trumbore_candidate, which keeps a t whose point
    // lies far from its triangle (hit_point_near_triangle), and such a candidate may have
    // culled the real winner. Those rays are traced again with the whole test, by the
    // serial reference; a frame of ordinary scenes has none.
    if (buffers.redo.size() < rays.size()) buffers.redo.resize(rays.size());
    std::vector<std::size_t> redo_counts(chunks);
    parallel_for_index(chunks, [&](std::size_t c) {
        const std::size_t begin = c * kChunk, end = std::min(rays.size(), (c + 1) * kChunk);
        redo_counts[c] = kernels.finish_hits(rays, begin, end, keys.data(),
                                             scene.intersect.data(), scene.records.data(),
                                             hits.data(), buffers.redo.data() + begin,
                                             prefetch_winners);
    }, 1);
    std::vector<std::uint32_t> redo;  // in ray order, whatever the schedule
    for (std::size_t c = 0; c < chunks; ++c) {
        const auto first = buffers.redo.begin() + static_cast<std::ptrdiff_t>(c * kChunk);
        redo.insert(redo.end(), first, first + static_cast<std::ptrdiff_t>(redo_counts[c]));
    }
    retrace_with_whole_test(scene, rays, hits, redo);
    return buffers.scratch.total_stats();
}

}  // namespace glint
