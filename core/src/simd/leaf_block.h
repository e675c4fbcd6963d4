#pragma once
// A leaf's triangles as structure-of-arrays, gathered once per leaf from the frame's
// FullTriangle array, and the kernel signature every ISA implements.

#include <cstdint>
#include <span>
#include <vector>

#include "glint/flat_scene.h"
#include "glint/isa.h"
#include "glint/ray.h"

namespace glint::simd {

/// The widest vector: blocks are padded to a multiple of this.
inline constexpr std::size_t kMaxLanes = 16;

/// Moeller-Trumbore inputs of a leaf's triangles, one array per component. Padding lanes
/// are zero-area triangles (all zero), which the test rejects like any other: the masked
/// tail needs no scalar remainder.
struct LeafBlock {
    enum Component { v0x, v0y, v0z, e1x, e1y, e1z, e2x, e2y, e2z, ngx, ngy, ngz, kComponents };
    std::vector<float> lanes[kComponents];
    std::vector<std::uint32_t> ids;
    std::size_t count = 0;   // real triangles
    std::size_t padded = 0;  // count rounded up to kMaxLanes

    const float* at(Component c) const { return lanes[c].data(); }
    void gather(const FlatScene& scene, std::span<const Triangle> triangles);
};

/// Tests one ray against every triangle of the block and keeps the closest hit in `best`
/// (tie rule of ray.h), with exactly the arithmetic of intersect_moller_trumbore.
using LeafKernel = void (*)(const LeafBlock& block, Vec3 origin, Vec3 direction, float tnear,
                            Hit& best);

void intersect_leaf_scalar(const LeafBlock&, Vec3, Vec3, float, Hit&);
void intersect_leaf_sse4(const LeafBlock&, Vec3, Vec3, float, Hit&);
void intersect_leaf_avx2(const LeafBlock&, Vec3, Vec3, float, Hit&);
void intersect_leaf_avx512(const LeafBlock&, Vec3, Vec3, float, Hit&);

/// The kernel of a resolved ISA (not automatic).
LeafKernel leaf_kernel(Isa isa);

}  // namespace glint::simd
