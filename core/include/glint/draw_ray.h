#pragma once
// Step 5 of the thesis's frame: traced hits become DrawRay records, one GL_POINTS vertex
// each, grouped by the material they hit so that each material is one draw call.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "glint/flat_scene.h"
#include "glint/ray.h"
#include "glint/reflection_rays.h"

namespace glint {

/// One hit, as the R-buffer pass reads it: 32 bytes, so a 1280 x 720 frame's records fit in
/// 29.5 MB of vertex buffer.
struct DrawRay {
    Vec3 origin;          // 12 B: world-space point of the reflective pixel the colour belongs
                          //       to (the vertex shader projects it onto that pixel)
    Vec3 hit;             // 12 B: world-space hit point, interpolated with the barycentrics
    std::uint32_t normal; //  4 B: shading normal turned toward the ray, signed normalized
                          //       10:10:10 (GL_INT_2_10_10_10_REV); the top 2 bits are padding
    std::uint32_t texcoord;  // 4 B: two IEEE halves, u in the low 16 bits (GL_HALF_FLOAT x 2)
};
static_assert(sizeof(DrawRay) == 32, "DrawRay is the 32-byte vertex of the R-buffer pass");

/// A contiguous run of records that hit one material.
struct MaterialRange {
    std::uint32_t material = 0;
    std::uint32_t first = 0;
    std::uint32_t count = 0;
};

struct DrawRayBatch {
    std::vector<DrawRay> records;      // grouped by material, ray order within a material
    std::vector<MaterialRange> ranges; // ascending material, non-empty ranges only
};

/// Rays a task of pack_draw_rays handles.
inline constexpr std::size_t kPackChunk = 4096;

/// Packs every hit of `batch` (misses are skipped), in parallel. Deterministic: a counting
/// sort by material that keeps the rays' order, whatever the thread count.
void pack_draw_rays(const FlatScene& scene, const RayBatch& batch, std::span<const Hit> hits,
                    DrawRayBatch& out);

/// The packing of one normal component and its inverse, as GL reads it (c / 511, at least -1).
std::uint32_t pack_snorm10x3(Vec3 n);
Vec3 unpack_snorm10x3(std::uint32_t packed);

}  // namespace glint
