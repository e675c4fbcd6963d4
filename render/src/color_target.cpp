#include "glint/render/color_target.h"

#include <cstring>
#include <vector>

#include "glint/render/gbuffer.h"
#include "glint/render/gl_error.h"

namespace glint::render {

ColorTarget::ColorTarget(std::string name, int width, int height, GLenum format,
                         bool with_depth, GLenum filter)
    : width_(width), height_(height) {
    color_ = Texture2D::create();
    glTextureStorage2D(color_.id(), 1, format, width, height);
    glTextureParameteri(color_.id(), GL_TEXTURE_MIN_FILTER, static_cast<GLint>(filter));
    glTextureParameteri(color_.id(), GL_TEXTURE_MAG_FILTER, static_cast<GLint>(filter));
    glTextureParameteri(color_.id(), GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTextureParameteri(color_.id(), GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    framebuffer_ = Framebuffer::create();
    glNamedFramebufferTexture(framebuffer_.id(), GL_COLOR_ATTACHMENT0, color_.id(), 0);
    if (with_depth) {
        depth_ = Texture2D::create();
        glTextureStorage2D(depth_.id(), 1, GL_DEPTH_COMPONENT24, width, height);
        glNamedFramebufferTexture(framebuffer_.id(), GL_DEPTH_ATTACHMENT, depth_.id(), 0);
    }
    check_framebuffer(framebuffer_.id(), name);
    check_gl(name.c_str());
}

std::vector<std::uint8_t> ColorTarget::read_rgb8() const {
    const std::size_t row = static_cast<std::size_t>(width_) * 3;
    std::vector<std::uint8_t> bottom_up(row * static_cast<std::size_t>(height_));
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glNamedFramebufferReadBuffer(framebuffer_.id(), GL_COLOR_ATTACHMENT0);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, framebuffer_.id());
    glReadPixels(0, 0, width_, height_, GL_RGB, GL_UNSIGNED_BYTE, bottom_up.data());
    glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
    check_gl("reading an image back");
    // GL's rows run bottom-up; images run top-down.
    std::vector<std::uint8_t> top_down(bottom_up.size());
    for (int y = 0; y < height_; ++y) {
        std::memcpy(&top_down[static_cast<std::size_t>(y) * row],
                    &bottom_up[static_cast<std::size_t>(height_ - 1 - y) * row], row);
    }
    return top_down;
}

}  // namespace glint::render
