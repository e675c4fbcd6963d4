#pragma once
// The CPU reference of the GL frame: every pixel's primary ray is traced (the GL frame
// rasterizes instead), then the same reflection rule, the same shading model
// (glint/shading.h) and the same 8-bit sRGB storage of each R-buffer level. It exists to
// prove the GL pipeline; it is not fast.

#include <cstdint>
#include <vector>

#include "glint/dacrt.h"
#include "glint/image.h"
#include "glint/scene.h"

namespace glint {

struct ReferenceOptions {
    /// Reflection bounces: 0 = none, 1 = the thesis, more = its future work (section 7.3).
    int bounces = 1;
    DacrtOptions tracer;
};

struct ReferenceFrame {
    Image image;
    /// One byte per pixel, 1 where the 3 x 3 neighbourhood sees another surface (another
    /// material along the ray path, a miss, or a jump in distance): there a rasterized frame
    /// and a ray-traced one may rightly disagree by a pixel, so comparisons leave them out.
    std::vector<std::uint8_t> silhouette;
};

/// Renders `scene` as seen by `camera`, camera.width x camera.height pixels.
ReferenceFrame render_reference(const Scene& scene, const Camera& camera,
                                const ReferenceOptions& options = {});

}  // namespace glint
