#pragma once
// The kernels of the tracer, each written once against a vector type (filter_kernel.h,
// leaf_kernel.h, ray_io_kernel.h) and compiled for every ISA: the ray-box filter over a ray
// stream, the leaf's all-pairs test, and the per-ray passes at the two ends of a trace.
// Every ISA gives the same answers, bit for bit.

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <span>

#include "glint/aabb.h"
#include "glint/isa.h"
#include "glint/ray.h"
#include "glint/triangle.h"
#include "../hit_key.h"
#include "plane_split.h"
#include "ray_stream.h"

namespace glint::simd {

/// The point that orders a node's children: its box's centre. A ray whose origin lies below
/// it on the split axis most likely enters the lower child first, wherever it points; the
/// rays of a trace of secondary rays start inside the scene, among its triangles.
inline Vec3 ordering_centre(const Aabb& box) { return (box.lo + box.hi) * 0.5f; }

/// Per axis, how many rays' origins lie below `centre` (origin < centre): the near child of
/// the node whose box centre it is is the lower one if they are at least half the rays.
using BelowCentre = std::array<std::size_t, 3>;

/// What a filter kept: how many rays, and how many of them start below the centre of the
/// box they were kept for (ordering_centre), which orders the children of the node they go
/// to.
struct FilterResult {
    std::size_t count = 0;
    BelowCentre below_centre = {};

    /// Adds another run's rays (a chunk of the same filter).
    FilterResult& operator+=(const FilterResult& part) {
        count += part.count;
        for (std::size_t axis = 0; axis < 3; ++axis) below_centre[axis] += part.below_centre[axis];
        return *this;
    }
};

/// Keeps the rays that may hit inside `box` (ray_overlaps_box of ray_box.h from `tnear`,
/// the trace's RayStarts::floor, with the ray's margin added to `box_margin`, and the same
/// arithmetic), moved to the front of `rays` in their order; the others follow, in their
/// order. `scratch` holds the others meanwhile: it must be a stream of at least rays.size
/// rays.
using PartitionKernel = FilterResult (*)(RayStream rays, float tnear, const Aabb& box,
                                         float box_margin, RayStream scratch);

/// Both children's filters in one pass, for a split whose stream is not needed afterwards:
/// the rays that may hit inside `near_box` are moved to the front of `rays` in their order
/// (what follows them is unspecified), and those that may hit inside `far_box` are copied
/// into `far_out` (at least rays.size rays), in order.
struct SplitResult {
    FilterResult near, far;
};
using SplitKernel = SplitResult (*)(RayStream rays, float tnear, const Aabb& near_box,
                                    float near_margin, const Aabb& far_box, float far_margin,
                                    RayStream far_out);

/// A split of many rays in parallel chunks, in two passes whose result is the SplitKernel's,
/// bit for bit, with the near rays copied out too. The first pass finds the sides of
/// rays[begin, end) (begin a multiple of kMaxLanes) by the SplitKernel's filters: one word
/// per block of W rays (the ISA's lanes) from sides[0], the near rays' bits in its low 16
/// bits and the far rays' in its high 16, and their counts.
using SplitSidesKernel = SplitResult (*)(RayStream rays, std::size_t begin, std::size_t end,
                                         float tnear, const Aabb& near_box, float near_margin,
                                         const Aabb& far_box, float far_margin,
                                         std::uint32_t* sides);
/// The second pass copies the near rays of rays[begin, end), in order, to `near_out` from
/// record near_at, and the far ones to `far_out` from far_at, by the sides the first pass
/// found (from sides[0]); it writes no record at or past near_end or far_end, so that
/// chunks placed in parallel write disjoint records. A side whose output has no fields (a
/// default RayStream) is not copied: a child that keeps every ray traces the stream itself.
struct SplitPlace {
    RayStream near_out;
    std::size_t near_at, near_end;
    RayStream far_out;
    std::size_t far_at, far_end;
};
using SplitPlaceKernel = void (*)(RayStream rays, std::size_t begin, std::size_t end,
                                  const std::uint32_t* sides, const SplitPlace& place);

/// Where each chunk of a split in chunks places its rays, after the chunks before it, from
/// what the first pass `found` in each (places: as many); returns the whole split's counts.
inline SplitResult place_chunks(std::span<const SplitResult> found, RayStream near_out,
                                RayStream far_out, std::span<SplitPlace> places) {
    SplitResult total;
    for (std::size_t c = 0; c < found.size(); ++c) {
        places[c] = {near_out, total.near.count, total.near.count + found[c].near.count,
                     far_out,  total.far.count,  total.far.count + found[c].far.count};
        total.near += found[c].near;
        total.far += found[c].far;
    }
    return total;
}

/// The closest hit so far of each ray of a leaf, in stream order: t, and the scene's
/// triangle id (Hit::prim) as the bits of a float (kMissPrim for none). Arrays of at least
/// rays.size + kMaxLanes.
struct LeafBest {
    float* t;
    float* prim;
};

/// Tests every ray of `rays`, which start where `starts` says, against every triangle of
/// `triangles` (the FlatScene records that Triangle::id names: their data in `intersect`,
/// their scene ids in `prims`) and lowers each ray's best (t, prim) under the tie rule of
/// ray.h, with exactly the arithmetic of
/// moller_trumbore_candidate: the caller checks each ray's winner's point
/// (hit_point_near_triangle). Kernels::leaf puts the rays in the lanes and broadcasts each
/// triangle; Kernels::leaf_triangle_lanes puts the triangles in the lanes and broadcasts each
/// ray, which wastes fewer lanes where rays are few and triangles many. The results are the
/// same, bit for bit.
using LeafKernel = void (*)(const RayStream& rays, RayStarts starts,
                            std::span<const Triangle> triangles,
                            const IntersectTriangle* intersect, const std::uint32_t* prims,
                            LeafBest best);

/// The leaf kernel copies its triangles' data, found by record, into an L1-resident buffer of
/// this many (6 KB, with their normals) before the rays' blocks test them. A leaf's
/// triangles are contiguous, but their records are scattered: a loop that only copies keeps
/// more of those reads in flight
/// than the test, whose arithmetic fills the core's window. On the full dragon's reflection
/// rays at one thread the leaves' share of the frame went from 34% to 31.5% (frames of the
/// two alternating in one process). The copy's wait for memory is still about 30% of the
/// leaf's time there (perf).
inline constexpr std::size_t kLeafBatch = 128;

/// What load_rays found in the rays it loaded.
struct LoadedRays {
    BelowCentre below_centre = {};  // how many start below the centre it was given
    float least_tnear = kInfinity;  // of the traceable rays (RayStarts::of)
    float greatest_tnear = -kInfinity;
};

/// Writes rays[begin, end) as the records [begin, end) of `out`, each with its index as id,
/// and sets each one's key to (tfar, kMissPrim) (hit_key.h); an untraceable ray gets the
/// record of store_ray and the key (+inf, kMissPrim). Counts the rays below `centre` (the
/// root's ordering_centre). Whole vectors are stored: unless `end` is the stream's end,
/// end - begin must be a multiple of kMaxLanes.
using LoadRaysKernel = LoadedRays (*)(std::span<const Ray> rays, std::size_t begin,
                                      std::size_t end, Vec3 centre, RayStream out,
                                      std::atomic<std::uint64_t>* keys);

/// The hits of rays[begin, end) from their final keys: t, u and v of each winner (its data
/// in `intersect` at the record `records` gives for its scene id) with exactly the
/// arithmetic of moller_trumbore_candidate, Hit{} for a miss. Returns how many
/// winners name a point too far from their triangle to be a hit (hit_point_near_triangle),
/// and writes their ray indices, in order, to `redo` (room for end - begin).
/// `prefetch_winners`: whether to ask for each winner's record entry and triangle blocks
/// ahead (ray_io_kernel.h), which pays where those tables outgrow a CPU's own cache and costs
/// where they fit in it; it changes no result.
using FinishHitsKernel = std::size_t (*)(std::span<const Ray> rays, std::size_t begin,
                                         std::size_t end, const std::atomic<std::uint64_t>* keys,
                                         const IntersectTriangle* intersect,
                                         const std::uint32_t* records, Hit* hits,
                                         std::uint32_t* redo, bool prefetch_winners);

struct Kernels {
    /// The vector width the ray kernels below were written for (V::kWidth): the lanes a
    /// split's side words hold, and what the tracer's leaf rules weigh.
    std::size_t lanes;
    PartitionKernel partition;
    SplitKernel split;
    SplitSidesKernel split_sides;
    SplitPlaceKernel split_place;
    LeafKernel leaf;
    LeafKernel leaf_triangle_lanes;
    LoadRaysKernel load_rays;
    FinishHitsKernel finish_hits;
    /// The splits' passes over a node's triangles (plane_split.h).
    TriangleKernels triangles = kBaselineTriangleKernels;
};

/// The kernels of a resolved ISA (not automatic).
Kernels kernels(Isa isa);

Kernels kernels_scalar();
Kernels kernels_sse4();
Kernels kernels_avx2();
Kernels kernels_avx512();
/// The AVX-512 triangle kernels where the CPU also has AVX-512 BW and BMI2, else the
/// AVX2 ones.
TriangleKernels triangle_kernels_avx512();
/// The AVX2 triangle kernels (call only where the CPU has AVX2).
TriangleKernels triangle_kernels_avx2();

}  // namespace glint::simd
