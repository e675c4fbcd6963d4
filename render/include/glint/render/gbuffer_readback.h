#pragma once
// Step 2 of the frame: the G-buffer's channels reach the CPU.
//
// Blocking: glReadPixels into client memory; the CPU waits for the G-buffer pass and the copy.
//
// Pixel buffer objects (the thesis's choice): two PBOs used in turn, with a fence each.
//
//   frame N:   G-buffer N --glReadPixels--> PBO[N % 2], fence[N % 2]      (returns at once)
//              map PBO[(N-1) % 2] after fence[(N-1) % 2]  -> rays of G-buffer N-1
//
// so the CPU traces the previous frame's G-buffer while the GPU copies the current one, and
// reflections lag the camera by one frame. The first frame, or the first after a size
// change, has no previous G-buffer: it waits for its own fence instead, so every frame has
// reflections (and the second frame traces that same G-buffer again).
//
// Memory layout in both modes, per channel (GBufferView): rows bottom-up as GL counts them,
// tightly packed (GL_PACK_ALIGNMENT 1), channel 0 then channel 1:
//
//   offset 0:            normals,   width * height * 8 bytes (RGBA16)
//   offset w * h * 8:    positions, width * height * 6 bytes (RGB16F)

#include <array>
#include <cstdint>
#include <vector>

#include "glint/reflection_rays.h"
#include "glint/render/gbuffer.h"
#include "glint/render/gl_object.h"
#include "glint/scene.h"

namespace glint::render {

/// A G-buffer as the CPU sees it, and the camera it was drawn with.
struct ReadbackFrame {
    GBufferView view;
    Camera camera;
};

class GBufferReadback {
public:
    explicit GBufferReadback(bool use_pbo) : use_pbo_(use_pbo) {}
    ~GBufferReadback();
    GBufferReadback(const GBufferReadback&) = delete;
    GBufferReadback& operator=(const GBufferReadback&) = delete;

    bool uses_pbo() const { return use_pbo_; }

    /// Starts reading `gbuffer` (drawn with `camera`) and returns the G-buffer to trace now:
    /// this one (blocking), or the previous one (PBO; see above). Valid until release().
    const ReadbackFrame& read(const GBuffer& gbuffer, const Camera& camera);
    /// Ends the use of the frame read() returned (unmaps the PBO).
    void release();

private:
    struct Slot {
        Buffer pbo;
        FenceSync fence;
        Camera camera;
        int width = 0, height = 0;
        bool filled = false;  // holds a G-buffer of width x height
    };

    const ReadbackFrame& read_blocking(const GBuffer& gbuffer, const Camera& camera);
    const ReadbackFrame& read_pbo(const GBuffer& gbuffer, const Camera& camera);

    bool use_pbo_;
    ReadbackFrame frame_;
    std::vector<std::uint8_t> client_;  // blocking mode: the channels, packed as in a PBO
    std::array<Slot, 2> slots_;
    std::size_t next_slot_ = 0;
    Slot* mapped_ = nullptr;
};

}  // namespace glint::render
