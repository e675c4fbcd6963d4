#include "glint/draw_ray.h"

#include <algorithm>
#include <cmath>

#include "glint/camera_rays.h"
#include "glint/half.h"
#include "glint/shading.h"
#include "task_sync.h"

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
    // A counting sort in chunks of rays, in parallel: pass 1 counts each chunk's hits of each
    // material, the offsets then give each (material, chunk) its slot in material order and
    // ray order, and pass 2 writes each chunk's records. The result does not depend on how
    // the chunks are scheduled. Pass 2 builds each hit's shading attributes from the scene
    // (FlatScene::full), scattered reads worth spreading over the cores.
    const std::size_t materials = scene.materials.size();
    const std::size_t chunks = (batch.rays.size() + kPackChunk - 1) / kPackChunk;
    const auto chunk_end = [&](std::size_t c) {
        return std::min(batch.rays.size(), (c + 1) * kPackChunk);
    };
    std::vector<std::uint32_t> slots(chunks * materials, 0);  // [chunk][material]
    parallel_for_index(chunks, [&](std::size_t c) {
        std::uint32_t* counts = slots.data() + c * materials;
        for (std::size_t i = c * kPackChunk; i < chunk_end(c); ++i) {
            if (hits[i].is_hit()) ++counts[scene.material(hits[i].prim)];
        }
    }, 1);
    out.ranges.clear();
    std::uint32_t total = 0;
    for (std::size_t m = 0; m < materials; ++m) {
        const std::uint32_t first = total;
        for (std::size_t c = 0; c < chunks; ++c) {
            const std::uint32_t count = slots[c * materials + m];
            slots[c * materials + m] = total;
            total += count;
        }
        if (total > first) {
            out.ranges.push_back({static_cast<std::uint32_t>(m), first, total - first});
        }
    }
    out.records.resize(total);
    parallel_for_index(chunks, [&](std::size_t c) {
        std::uint32_t* next = slots.data() + c * materials;
        for (std::size_t i = c * kPackChunk; i < chunk_end(c); ++i) {
            const Hit& hit = hits[i];
            if (!hit.is_hit()) continue;
            const FullTriangle tri = scene.full(hit.prim);
            const Vec2 uv = hit_texcoord(tri, hit);
            DrawRay& record = out.records[next[tri.material]++];
            record.origin = batch.surface_points[i];
            record.hit = hit_position(tri, hit);
            record.normal =
                pack_snorm10x3(face_toward(hit_normal(tri, hit), batch.rays[i].direction));
            record.texcoord = static_cast<std::uint32_t>(float_to_half(uv.x)) |
                              static_cast<std::uint32_t>(float_to_half(uv.y)) << 16;
        }
    }, 1);
}

}  // namespace glint
