#pragma once
// A texture to render into, with its framebuffer and an optional depth buffer: the
// R-buffers (GL_SRGB8) and the output image (GL_RGBA8).

#include <cstdint>
#include <string>
#include <vector>

#include "glint/render/gl_object.h"

namespace glint::render {

class ColorTarget {
public:
    ColorTarget() = default;
    /// Throws GlError naming `name` if the framebuffer is incomplete.
    ColorTarget(std::string name, int width, int height, GLenum format, bool with_depth,
                GLenum filter);

    int width() const { return width_; }
    int height() const { return height_; }
    GLuint texture() const { return color_.id(); }
    GLuint framebuffer() const { return framebuffer_.id(); }
    explicit operator bool() const { return bool(framebuffer_); }

    /// Reads the colour as 8-bit RGB, rows top to bottom.
    std::vector<std::uint8_t> read_rgb8() const;

private:
    int width_ = 0, height_ = 0;
    Texture2D color_;
    Texture2D depth_;
    Framebuffer framebuffer_;
};

}  // namespace glint::render
