#include "glint/draw_ray.h"

#include <algorithm>
#include <cmath>

#include "glint/camera_rays.h"
#include "glint/half.h"
#include "glint/shading.h"

namespace glint {

namespace {

std::uint32_t snorm10(float c) {
    // A NaN component (never produced by a unit normal) packs as 0 rather than as garbage.
    const float clamped = std::isnan(c) ? 0.0f : std::clamp(c, -1.0f, 1.0f);
    const auto code = static_cast<std::int32_t>(std::lround(clamped * 511.0f));
    return static_cast<std::uint32_t>(code) & 0x3FFu;
}

float from_snorm10(std::uint32_t field) {
    const std::uint32_t bits = field & 0x3FFu;
    const std::int32_t code = (bits & 0x200u) ? static_cast<std::int32_t>(bits) - 1024
                                               : static_cast<std::int32_t>(bits);
    return std::max(static_cast<float>(code) / 511.0f, -1.0f);
}

Vec2 hit_texcoord(const FullTriangle& tri, const Hit& hit) {
    const float w = 1.0f - hit.u - hit.v;
    return {tri.uv0.x * w + tri.uv1.x * hit.u + tri.uv2.x * hit.v,
            tri.uv0.y * w + tri.uv1.y * hit.u + tri.uv2.y * hit.v};
}

}  // namespace

std::uint32_t pack_snorm10x3(Vec3 n) { return snorm10(n.x) | snorm10(n.y) << 10 | snorm10(n.z) << 20; }

Vec3 unpack_snorm10x3(std::uint32_t packed) {
    return {from_snorm10(packed), from_snorm10(packed >> 10), from_snorm10(packed >> 20)};
}

void pack_draw_rays(const FlatScene& scene, const RayBatch& batch, std::span<const Hit> hits,
                    DrawRayBatch& out) {
    // Pass 1: count the hits of each material; pass 2: place each record at its slot.
    std::vector<std::uint32_t> offsets(scene.materials.size() + 1, 0);
    for (std::size_t i = 0; i < batch.rays.size(); ++i) {
        if (hits[i].is_hit()) ++offsets[scene.full[hits[i].prim].material + 1];
    }
    out.ranges.clear();
    for (std::size_t m = 0; m < scene.materials.size(); ++m) {
        const std::uint32_t count = offsets[m + 1];
        offsets[m + 1] += offsets[m];
        if (count > 0) out.ranges.push_back({static_cast<std::uint32_t>(m), offsets[m], count});
    }
    out.records.resize(offsets.back());
    for (std::size_t i = 0; i < batch.rays.size(); ++i) {
        const Hit& hit = hits[i];
        if (!hit.is_hit()) continue;
        const FullTriangle& tri = scene.full[hit.prim];
        const Vec2 uv = hit_texcoord(tri, hit);
        DrawRay& record = out.records[offsets[tri.material]++];
        record.origin = batch.surface_points[i];
        record.hit = hit_position(tri, hit);
        record.normal = pack_snorm10x3(face_toward(hit_normal(tri, hit), batch.rays[i].direction));
        record.texcoord = static_cast<std::uint32_t>(float_to_half(uv.x)) |
                          static_cast<std::uint32_t>(float_to_half(uv.y)) << 16;
    }
}

}  // namespace glint
