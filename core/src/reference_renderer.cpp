#include "glint/reference_renderer.h"

#include <cmath>
#include <cstdlib>

#include "glint/camera_rays.h"
#include "glint/flat_scene.h"
#include "glint/reflection_rays.h"
#include "glint/shading.h"

namespace glint {

namespace {

// What one level of the ray path (primary, bounce 1, ...) saw at each pixel.
struct Level {
    std::vector<Vec3> direct;          // shaded hit, or the background on a miss
    std::vector<float> reflectivity;   // 0 on a miss
    std::vector<float> distance;       // t, +inf on a miss
    std::vector<std::uint32_t> material;  // kMissPrim on a miss
    std::vector<std::uint8_t> reached;    // 1 where a ray of this level exists
};

Level shade_level(const FlatScene& flat, const Scene& scene, const RayBatch& batch,
                  const std::vector<Hit>& hits, std::size_t pixels) {
    Level level;
    level.direct.assign(pixels, scene.background);
    level.reflectivity.assign(pixels, 0.0f);
    level.distance.assign(pixels, kInfinity);
    level.material.assign(pixels, kMissPrim);
    level.reached.assign(pixels, 0);
    for (std::size_t i = 0; i < batch.rays.size(); ++i) {
        const std::uint32_t p = batch.rays[i].id;
        level.reached[p] = 1;
        if (!hits[i].is_hit()) continue;
        const FullTriangle tri = flat.full(hits[i].prim);
        const Material& material = flat.materials[tri.material];
        const Vec3 normal = face_toward(hit_normal(tri, hits[i]), batch.rays[i].direction);
        level.direct[p] =
            shade(material.base_color, hit_position(tri, hits[i]), normal, scene.light_position);
        level.reflectivity[p] = material.reflectivity;
        level.distance[p] = hits[i].t * length(batch.rays[i].direction);
        level.material[p] = tri.material;
    }
    return level;
}

Vec3 through_srgb8(Vec3 c) {  // what an 8-bit sRGB render target keeps of a colour
    return {decode_srgb8(encode_srgb8(c.x)), decode_srgb8(encode_srgb8(c.y)),
            decode_srgb8(encode_srgb8(c.z))};
}

bool differs(const std::vector<Level>& levels, std::size_t a, std::size_t b) {
    for (const Level& level : levels) {
        if (level.reached[a] != level.reached[b] || level.material[a] != level.material[b]) {
            return true;
        }
        const float ta = level.distance[a], tb = level.distance[b];
        if (std::isfinite(ta) && std::isfinite(tb) && std::fabs(ta - tb) > 0.05f * std::fmin(ta, tb)) {
            return true;
        }
    }
    return false;
}

}  // namespace

ReferenceFrame render_reference(const Scene& scene, const Camera& camera,
                                const ReferenceOptions& options) {
    FlatScene flat;
    flatten(scene, flat);
    const std::size_t pixels =
        static_cast<std::size_t>(camera.width) * static_cast<std::size_t>(camera.height);
    DacrtWorkspace workspace;
    const auto bounces = static_cast<std::size_t>(options.bounces < 0 ? 0 : options.bounces);

    // Level 0 is the primary rays (ids are pixel indices, top row first); level k the k-th
    // reflection, traced only from pixels whose level k-1 hit is reflective.
    std::vector<Level> levels;
    RayBatch batch;
    batch.rays = camera_rays(camera);
    batch.surface_points.resize(batch.rays.size());
    for (std::size_t level = 0; level <= bounces && !batch.rays.empty(); ++level) {
        std::vector<Hit> hits(batch.rays.size());
        trace_dacrt(flat, batch.rays, hits, options.tracer, workspace);
        levels.push_back(shade_level(flat, scene, batch, hits, pixels));
        RayBatch next;
        if (level < bounces) next_bounce_rays(flat, batch, hits, next);
        batch = std::move(next);
    }

    // Composite from the last level back to the first, as the R-buffer passes do: level k
    // mixes in level k+1 only where a bounce k+1 was asked for, and is stored as 8-bit sRGB
    // as its R-buffer stores it; a pixel with no ray at a level sees the background there.
    std::vector<Vec3> seen(pixels, through_srgb8(scene.background));
    for (std::size_t k = levels.size(); k-- > 1;) {
        const Level& level = levels[k];
        std::vector<Vec3> stored(pixels, through_srgb8(scene.background));
        for (std::size_t p = 0; p < pixels; ++p) {
            if (!level.reached[p]) continue;
            stored[p] = through_srgb8(
                k < bounces ? mix(level.direct[p], seen[p], level.reflectivity[p]) : level.direct[p]);
        }
        seen = std::move(stored);
    }

    ReferenceFrame frame;
    frame.image.width = camera.width;
    frame.image.height = camera.height;
    frame.image.rgb.resize(pixels * 3);
    for (std::size_t p = 0; p < pixels; ++p) {
        const Vec3 c = bounces > 0 ? mix(levels[0].direct[p], seen[p], levels[0].reflectivity[p])
                                   : levels[0].direct[p];
        frame.image.rgb[3 * p + 0] = encode_srgb8(c.x);
        frame.image.rgb[3 * p + 1] = encode_srgb8(c.y);
        frame.image.rgb[3 * p + 2] = encode_srgb8(c.z);
    }

    frame.silhouette.assign(pixels, 0);
    const int w = camera.width, h = camera.height;
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            const std::size_t p = static_cast<std::size_t>(y) * w + x;
            for (int dy = -1; dy <= 1 && !frame.silhouette[p]; ++dy) {
                for (int dx = -1; dx <= 1; ++dx) {
                    const int nx = x + dx, ny = y + dy;
                    if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
                    if (differs(levels, p, static_cast<std::size_t>(ny) * w + nx)) {
                        frame.silhouette[p] = 1;
                        break;
                    }
                }
            }
        }
    }
    return frame;
}

}  // namespace glint
