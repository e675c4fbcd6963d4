#pragma once
// The two kernels of the tracer, each written once against a vector type (filter_kernel.h,
// leaf_kernel.h) and compiled for every ISA: the ray-box filter over a ray stream and the
// leaf's all-pairs test. Every ISA gives the same answers, bit for bit.

#include <array>
#include <cstddef>
#include <span>

#include "glint/aabb.h"
#include "glint/isa.h"
#include "glint/triangle.h"
#include "ray_stream.h"

namespace glint::simd {

/// What a filter kept: how many rays, and how many of them point along +x, +y and +z
/// (direction >= 0), which orders the children of the node they go to.
struct FilterResult {
    std::size_t count = 0;
    std::array<std::size_t, 3> positive = {};
};

/// Keeps the rays that may hit inside `box` (ray_overlaps_box of ray_box.h, with the
/// ray's margin added to `box_margin`, and the same arithmetic), moved to the front of
/// `rays` in their order; the others follow, in their order. `scratch` holds the others
/// meanwhile: it must be a stream of at least rays.size rays.
using PartitionKernel = FilterResult (*)(RayStream rays, const Aabb& box, float box_margin,
                                         RayStream scratch);

/// Both children's filters in one pass, for a split whose stream is not needed afterwards:
/// the rays that may hit inside `near_box` are moved to the front of `rays` in their order
/// (what follows them is unspecified), and those that may hit inside `far_box` are copied
/// into `far_out` (at least rays.size rays), in order.
struct SplitResult {
    FilterResult near, far;
};
using SplitKernel = SplitResult (*)(RayStream rays, const Aabb& near_box, float near_margin,
                                    const Aabb& far_box, float far_margin, RayStream far_out);

/// The closest hit so far of each ray of a leaf, in stream order: t, and the triangle id as
/// the bits of a float (kMissPrim for none). Arrays of at least rays.size + kMaxLanes.
struct LeafBest {
    float* t;
    float* prim;
};

/// Tests every ray of `rays` against every triangle of `triangles` (their data read from
/// `full` by id) and lowers each ray's best (t, prim) under the tie rule of ray.h, with
/// exactly the arithmetic of intersect_moller_trumbore. The rays sit in the lanes; each
/// triangle is broadcast, so nothing is transposed.
using LeafKernel = void (*)(const RayStream& rays, std::span<const Triangle> triangles,
                            const FullTriangle* full, LeafBest best);

struct Kernels {
    PartitionKernel partition;
    SplitKernel split;
    LeafKernel leaf;
};

/// The kernels of a resolved ISA (not automatic).
Kernels kernels(Isa isa);

Kernels kernels_scalar();
Kernels kernels_sse4();
Kernels kernels_avx2();
Kernels kernels_avx512();

}  // namespace glint::simd
