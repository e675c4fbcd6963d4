#pragma once
// The thesis's frame (chapter 4) in OpenGL 4.5, driven by the app:
//   1 G-buffer pass      scene -> normals + reflectivity bit, positions, depth
//   2 readback           glReadPixels, blocking or through two PBOs (gbuffer_readback.h)
//   3 ray generation     reflective pixels -> reflection rays (core: reflection_rays.h)
//   4 trace              core's DACRT on the triangles flattened this frame, per bounce
//   5 packing, upload    hits -> DrawRay records by material -> glBufferSubData
//   6 R-buffer pass      records drawn as points with the material shader, last bounce first
//   7 final pass         forward shading mixed with the R-buffer, sRGB output
// Needs a current OpenGL 4.5 core context (EglContext or GlfwWindow) for its whole life.

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "glint/dacrt.h"
#include "glint/draw_ray.h"
#include "glint/image.h"
#include "glint/reflection_rays.h"
#include "glint/scene.h"

namespace glint::render {

struct RenderOptions {
    /// G-buffer and R-buffer size as a fraction of the output (mixed resolution), 0.1 .. 1.
    float gbuffer_scale = 1.0f;
    /// Each reflective pixel is traced every n-th frame (n >= 1); the R-buffer keeps the rest.
    int interlace = 1;
    /// Reflection bounces, >= 0: 0 turns reflections off; more than one is the thesis's
    /// future work (section 7.3).
    int bounces = 1;
    /// Read the G-buffer through two PBOs (reflections one frame late) instead of blocking.
    bool use_pbo = true;
    DacrtOptions tracer;
};

/// Throws std::invalid_argument naming the first option out of range.
void validate(const RenderOptions& options);

enum class Stage : std::size_t {
    flatten,         // CPU: scene -> triangle arrays
    scene_upload,    // CPU: triangles -> vertex buffer
    gbuffer,         // GPU pass
    readback,        // GPU copy; CPU wait and map
    ray_generation,  // CPU, every bounce
    trace,           // CPU, every bounce
    packing,         // CPU
    upload,          // CPU: glBufferSubData of the DrawRay records
    rbuffer,         // GPU pass, every bounce
    final_pass,      // GPU pass
};
inline constexpr std::size_t kStageCount = 10;
const char* stage_name(Stage stage);

struct FrameTimings {
    /// Time the CPU spent in each stage (for GPU passes: issuing their commands).
    std::array<double, kStageCount> cpu_ms{};
    /// GPU time of the GL passes and the readback copy (timestamp queries); -1 for CPU stages.
    std::array<double, kStageCount> gpu_ms{};
    double frame_ms = 0;              // CPU clock, whole render() call
    std::size_t reflection_rays = 0;  // traced this frame, all bounces
    std::size_t reflection_hits = 0;
    std::uint64_t frame = 0;          // 0 for the first frame rendered
};

class Renderer {
public:
    explicit Renderer(const RenderOptions& options = {});
    ~Renderer();
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;

    /// Takes effect at the next frame (buffers are reallocated as needed).
    void set_options(const RenderOptions& options);
    const RenderOptions& options() const;

    /// Renders one frame of `scene` seen by `camera` (camera.width x camera.height pixels)
    /// into the output framebuffer. Throws GlError or std::invalid_argument.
    void render(const Scene& scene, const Camera& camera);

    /// The last frame, rows top to bottom.
    Image read_image() const;
    /// The framebuffer holding the last frame (RGBA8, sRGB-encoded values), for blits.
    unsigned output_framebuffer() const;
    int output_width() const;
    int output_height() const;
    const FrameTimings& timings() const;

    // Inspection, for tests and tools.
    int gbuffer_width() const;
    int gbuffer_height() const;
    /// The current G-buffer, read back blocking (rows bottom-up, packed as in GBufferView).
    std::vector<std::uint16_t> read_gbuffer_channel(std::size_t channel) const;
    /// The records the last frame drew for bounce b (0 = first reflection).
    const DrawRayBatch& draw_rays(std::size_t bounce) const;
    /// Bounce b's R-buffer, rows top to bottom.
    Image read_rbuffer(std::size_t bounce) const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace glint::render
