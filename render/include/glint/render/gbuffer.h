#pragma once
// The G-buffer of the thesis (chapter 4): one table of channels drives the framebuffer's
// attachments, the fragment shader's outputs and the readback formats.

#include <array>
#include <cstdint>
#include <string>

#include "glint/render/gl_object.h"

namespace glint::render {

struct GBufferChannel {
    const char* name;        // the fragment shader's output variable
    GLenum internal_format;  // texture storage
    GLenum read_format;      // glReadPixels format and type: what the CPU receives
    GLenum read_type;
    int components;          // per pixel, as read back
    int component_bytes;
};

/// Attachment i is kGBufferChannels[i]; the order is that of GBufferView (core).
inline constexpr std::array<GBufferChannel, 2> kGBufferChannels = {{
    // View-space normal remapped to [0, 1]; alpha: the reflectivity bit.
    {"g_normal", GL_RGBA16, GL_RGBA, GL_UNSIGNED_SHORT, 4, 2},
    // View-space position.
    {"g_position", GL_RGB16F, GL_RGB, GL_HALF_FLOAT, 3, 2},
}};
inline constexpr std::size_t kNormalChannel = 0;
inline constexpr std::size_t kPositionChannel = 1;

/// The fragment shader declarations of the channels: "layout(location = i) out vec4 name;".
std::string gbuffer_output_declarations();

/// Bytes one channel takes when read back tightly packed.
inline std::size_t channel_bytes(const GBufferChannel& c, int width, int height) {
    return static_cast<std::size_t>(width) * static_cast<std::size_t>(height) *
           static_cast<std::size_t>(c.components * c.component_bytes);
}

class GBuffer {
public:
    /// Allocates every channel and a 24-bit depth buffer; throws GlError if the framebuffer
    /// is incomplete.
    GBuffer(int width, int height);

    int width() const { return width_; }
    int height() const { return height_; }
    GLuint framebuffer() const { return framebuffer_.id(); }
    GLuint texture(std::size_t channel) const { return textures_[channel].id(); }

private:
    int width_, height_;
    std::array<Texture2D, kGBufferChannels.size()> textures_;
    Texture2D depth_;
    Framebuffer framebuffer_;
};

/// glReadPixels of one channel, tightly packed, rows bottom-up, to `destination`: an address
/// in client memory when no pixel pack buffer is bound, an offset into it when one is.
void read_channel(const GBuffer& gbuffer, std::size_t channel, std::uintptr_t destination);

/// Throws GlError naming `name` and the status if the framebuffer is not complete.
void check_framebuffer(GLuint framebuffer, const std::string& name);

}  // namespace glint::render
