#pragma once
// Step 3 of the thesis's frame: a read-back G-buffer becomes reflection rays, and (its
// future work, section 7.3) hits on reflective surfaces become the next bounce's rays.
// No OpenGL here: the renderer hands over the bytes glReadPixels wrote.

#include <cstdint>
#include <span>
#include <vector>

#include "glint/flat_scene.h"
#include "glint/ray.h"
#include "glint/scene.h"

namespace glint {

/// A read-back G-buffer, rows bottom-up as GL writes them, tightly packed.
struct GBufferView {
    int width = 0, height = 0;
    /// 4 per pixel, RGBA16 unsigned normalized: view-space normal * 0.5 + 0.5, and alpha
    /// 65535 where the surface is reflective (the reflectivity bit), 0 elsewhere.
    std::span<const std::uint16_t> normals;
    /// 3 per pixel, RGB16F (IEEE half): view-space position.
    std::span<const std::uint16_t> positions;
};

/// Rays and, for each, the world-space point of the reflective pixel it belongs to (where
/// its colour is drawn). A ray's id is that pixel's index, y * width + x, y from the bottom.
struct RayBatch {
    std::vector<Ray> rays;
    std::vector<Vec3> surface_points;

    void clear() {
        rays.clear();
        surface_points.clear();
    }
};

/// Which pixels trace this frame: those with index % interlace == phase.
struct Interlace {
    int every = 1;  // n >= 1: each pixel traces once every n frames
    int phase = 0;  // 0 .. n-1, advanced by the renderer each frame
};

/// The origin's offset along the normal, as a fraction of the view depth: a half float keeps
/// 11 significant bits, so the read-back depth is off by up to |z| * 2^-11; twice that puts
/// the origin safely on the visible side of the surface it came from.
inline constexpr float kGBufferOriginOffset = 1.0f / 1024.0f;

/// One reflection ray per reflective pixel selected by `interlace`, in world space:
///  - the position's depth is read back, and the point is put on the pixel's own view ray
///    (so that the point projects exactly onto its pixel when its colour is drawn);
///  - the normal comes back to [-1, 1] and is normalised;
///  - direction = P - 2 (P . N) N in view space, then turned into world space;
///  - the origin is P moved by kGBufferOriginOffset * |z| along N turned toward the eye.
/// `camera` is the camera the G-buffer was drawn with (its aspect, not the G-buffer's size,
/// sets the projection). Pixels whose values are not finite are skipped.
void gbuffer_reflection_rays(const GBufferView& gbuffer, const Camera& camera,
                             Interlace interlace, RayBatch& out);

/// The ray reflected at `hit` of `ray`: from the hit point moved kSecondaryOffset along the
/// geometric normal on the incoming side, along the incoming direction reflected about the
/// interpolated normal. Keeps the ray's id; tnear = 0, tfar = +inf.
Ray reflected_ray(const FlatScene& scene, const Ray& ray, const Hit& hit);

/// The next bounce: a reflected ray for each hit on a reflective material (reflectivity > 0),
/// keeping its ray id and surface point.
void next_bounce_rays(const FlatScene& scene, const RayBatch& batch, std::span<const Hit> hits,
                      RayBatch& out);

}  // namespace glint
