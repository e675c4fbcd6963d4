#pragma once
// Divide-and-conquer ray tracing as the thesis describes it (after Mora 2011, "Naive ray
// tracing: a divide-and-conquer approach"): no acceleration structure is kept. At each step
// the triangles are split at the median centroid on the longest axis of their centroid
// bounds (std::nth_element), the rays are filtered against each half's box, and both halves
// recurse; when few rays or few triangles remain, every pair is tested.
//
// trace_dacrt_reference is the serial reference. It partitions an index list of rays in place
// (each child re-filters the parent's list), visits the nearer child first by the rays' majority
// direction, and skips a child for a ray whose closest hit is already nearer than the box.

#include <cstddef>
#include <memory>
#include <span>

#include "glint/flat_scene.h"
#include "glint/isa.h"
#include "glint/ray.h"

namespace glint {

namespace simd {
struct Kernels;  // the tracer's SIMD kernels, internal to core (core/src/simd/kernels.h)
}

/// How trace_dacrt splits a node's triangles.
enum class DacrtSplit {
    /// The thesis: std::nth_element at the median centroid of the longest axis.
    median,
    /// 16 centroid bins on the longest axis, cut where the surface-area heuristic
    /// (area x count of each side) is least: two passes over the triangles per node, and
    /// both children's boxes come from the bins.
    binned_sah,
    /// The midpoint of the longest axis of the centroid box, placed in one pass that also
    /// finds both children's boxes. Its tree is a little worse than binned_sah's (3-4% more
    /// ray-box tests on dragon-room) but each node costs one pass over its triangles
    /// instead of two, which pays where triangles are many (docs/performance-history.md).
    midpoint,
};

/// Thresholds of the recursion.
struct DacrtOptions {
    /// Stop splitting when at most this many rays remain: test all pairs.
    std::size_t leaf_max_rays = 8;
    /// Stop splitting when at most this many triangles remain: test all pairs.
    std::size_t leaf_max_triangles = 8;
    /// trace_dacrt only: a node is also a leaf when it has few rays for its triangles, at
    /// most leaf_cost_ratio x log2(triangles) (rounded up), and rays x triangles is below
    /// leaf_cost_max_work and parallel_min_work (so a node that may spawn tasks is never
    /// made a leaf by cost).
    /// Splitting such a node all the way down costs about log2(triangles) passes of binning
    /// and partitioning over its triangles, and one triangle's share of a pass costs about
    /// as much as 12 to 24 ray-triangle tests of the 16-lane leaf (measured, see
    /// docs/performance-history.md), so testing every pair is cheaper. Narrower ISAs' leaves are
    /// slower: an ISA of W lanes uses the ratio x (W / 16)^2. Squared, not W / 16: on the
    /// second host (AVX2 on 128-bit units, which take a ymm operation in two halves) W / 16
    /// kept far too many pairs, and the full dragon's frames were 7-15% slower than with
    /// a quarter of its limit (docs/tracer.md). 0: the thesis's rule alone.
    std::size_t leaf_cost_ratio = 16;

    // trace_dacrt only: when a split runs its two children as parallel tasks. Below these
    // sizes a node recurses serially (a task costs about a microsecond; a node of 2^16
    // ray-triangle pairs costs far more). None depends on the thread count, so the work
    // split, and with it every answer, is the same on any machine.
    /// A node's rays x triangles must reach this to spawn.
    std::size_t parallel_min_work = std::size_t{1} << 16;
    /// A node must hold at least this many rays to spawn.
    std::size_t parallel_min_rays = 256;
    /// Splits spawn only this close to the root; each spawn copies the far child's rays, so
    /// this bounds the extra memory to parallel_max_depth x rays x 32 bytes. 8 allows up to
    /// 256 tasks, enough for 16 cores. A far child that another thread takes while its near
    /// sibling runs is not culled by the sibling's hits; one that runs after it is
    /// (docs/tracer.md), so deeper spawning costs little work.
    std::size_t parallel_max_depth = 8;
    /// A split that spawns, of at least this many rays, at a depth below log2(threads)
    /// (rounded up: the root's alone at 2 threads), where the other threads would wait for
    /// it, filters its rays in parallel chunks of 8192: one pass finds each ray's sides, a
    /// second copies both children's rays out. That costs more CPU time than the one-pass
    /// filter but puts the idle threads to work; its streams are the one-pass filter's, to
    /// the bit, so neither this nor the thread count changes any answer. Those splits copy
    /// the near child's rays too: at most log2(threads) x rays x 32 bytes more memory.
    std::size_t parallel_split_min_rays = std::size_t{1} << 15;
    /// A split that does not spawn filters its stream in place twice, as the thesis does:
    /// for the near child, keeping the other rays behind them, then again for the far child
    /// after the near one. Where nothing reads the stream afterwards (below splits that did
    /// not keep it either), it may instead filter for both children in one pass, as a
    /// spawning split does, copying the far child's rays out; the far child then runs after
    /// the near one, its bounds lowered to the near child's hits. On a 2-core AVX2 host one
    /// pass took 12-17% off dragon-room:4's reflection frames (docs/performance-history.md). The
    /// copies a task holds at once are at most this many times the rays it started with
    /// (the trace's at the root, a child's at a spawning split); splits past that filter in
    /// place. So these copies add at most this factor times the memory of the trace's rays
    /// and of the spawned children's streams. 0: always in place.
    std::size_t serial_copy_factor = 4;

    /// trace_dacrt only. The median split cannot separate a few huge triangles (a room's
    /// walls) from the small ones around their centres, so every node along their path keeps
    /// a room-sized box and all its rays. With this on, a node whose triangles include a
    /// few large ones (spanning over half the node's box on its longest axis, at most 1/8 of
    /// the node's triangles) splits them off from the rest instead. Off: the thesis's split.
    bool isolate_large_triangles = true;
    /// Isolation is tried only this close to the root.
    std::size_t isolate_max_depth = 24;

    /// trace_dacrt only: the instruction set of the filters and leaves (the answers are the
    /// same for every one). An ISA the CPU lacks is an error.
    Isa isa = Isa::automatic;

    /// trace_dacrt only: the split of the remaining triangles.
    DacrtSplit split = DacrtSplit::midpoint;
    /// From this depth on every split halves the triangles by index, so the depth is at most
    /// this plus log2(triangles) whatever the scene (an unbalanced SAH split could otherwise
    /// peel one triangle per level).
    std::size_t balanced_below_depth = 48;

    /// trace_dacrt only, at more than one thread: a child of a spawning split with no fork
    /// above it (the root's) that is one leaf of at least this many rays lowers their keys
    /// with no lock (not under their stripes' locks) until the other child's tasks write
    /// keys (a key window, docs/tracer.md, "Key windows"). It changes no answer. (New
    /// options go at the end of the struct, so that scripts/ab-builds can still pass these
    /// options to older builds.)
    std::size_t window_min_rays = std::size_t{1} << 15;

    /// trace_dacrt only: a leaf by cost (leaf_cost_ratio) tests fewer pairs than this, as
    /// well as fewer than parallel_min_work. With the AVX-512 leaf on a Zen 5 host, a cap of
    /// 2^13 pairs made the full dragon's frames 1.06-1.08x as fast as parallel_min_work's
    /// 2^16 alone, and the smaller dragons' 1.00-1.04x (docs/performance.md, "Smaller
    /// leaves by cost").
    std::size_t leaf_cost_max_work = std::size_t{1} << 13;
};

/// Per-call counters, for benchmarks and tests of the recursion itself.
struct DacrtStats {
    std::size_t leaves = 0;
    std::size_t pair_tests = 0;  // ray-triangle tests in leaves
    std::size_t box_tests = 0;   // ray-box tests in filters
    std::size_t triangles_split = 0;  // triangles summed over the nodes that split
    std::size_t max_depth = 0;
    std::size_t chunked_splits = 0;  // splits whose rays were filtered in parallel chunks
    std::size_t copied_splits = 0;   // splits that copied without spawning (serial_copy_factor)
    std::size_t most_copied = 0;     // the most rays a task held copied by such splits at once
    std::size_t window_leaves = 0;   // leaves traced in a key window (plain key stores)
    std::size_t chunked_in_place = 0;  // children of chunked splits that kept every ray,
                                       // which traced their parent's stream, not a copy
    std::size_t leaves_on_every_thread = 0;  // short leaves traced first, their rays in
                                             // batches on every thread, before the sibling
};

/// The thesis's serial tracer, as written: traces every ray; hits.size() must equal
/// rays.size(). Answers are exactly the oracle's.
DacrtStats trace_dacrt_reference(const FlatScene& scene, std::span<const Ray> rays,
                                 std::span<Hit> hits, const DacrtOptions& options = {});

/// Buffers trace_dacrt reuses from one call to the next: a renderer keeps one and passes it
/// every frame, so that after the first frame a frame of the same size allocates nothing
/// (fresh multi-megabyte buffers cost page faults that serialise in the kernel). One trace
/// at a time per workspace.
class DacrtWorkspace {
public:
    DacrtWorkspace();
    ~DacrtWorkspace();
    DacrtWorkspace(const DacrtWorkspace&) = delete;
    DacrtWorkspace& operator=(const DacrtWorkspace&) = delete;

    struct Buffers;  // opaque: defined with the tracer, which alone uses them

private:
    // The tracer's entry for a given set of kernels (core/src/dacrt_with_kernels.h).
    friend DacrtStats trace_dacrt_with(const FlatScene&, std::span<const Ray>, std::span<Hit>,
                                       const DacrtOptions&, DacrtWorkspace&,
                                       const simd::Kernels&);
    std::unique_ptr<Buffers> buffers_;
};

/// The task-parallel tracer (oneTBB), with rays moved in memory as 32-byte records (after
/// Afra 2012, "Incoherent ray tracing without acceleration structures"). Runs in the caller's
/// task arena, so a tbb::global_control or task_arena limits its threads. Answers are
/// bit-identical to trace_dacrt_reference and the oracle for any thread count.
DacrtStats trace_dacrt(const FlatScene& scene, std::span<const Ray> rays, std::span<Hit> hits,
                       const DacrtOptions& options = {});

/// The same, with buffers kept across calls.
DacrtStats trace_dacrt(const FlatScene& scene, std::span<const Ray> rays, std::span<Hit> hits,
                       const DacrtOptions& options, DacrtWorkspace& workspace);

}  // namespace glint
