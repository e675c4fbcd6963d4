#include "glint/render/gbuffer.h"

#include <cstdio>

#include "glint/render/gl_error.h"

namespace glint::render {

std::string gbuffer_output_declarations() {
    std::string text = "\n";  // a leading newline marks literal text for ShaderProgram
    for (std::size_t i = 0; i < kGBufferChannels.size(); ++i) {
        text += "layout(location = " + std::to_string(i) + ") out vec4 " +
                kGBufferChannels[i].name + ";\n";
    }
    return text;
}

void read_channel(const GBuffer& gbuffer, std::size_t channel, std::uintptr_t destination) {
    const GBufferChannel& c = kGBufferChannels.at(channel);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glNamedFramebufferReadBuffer(gbuffer.framebuffer(),
                                 GL_COLOR_ATTACHMENT0 + static_cast<GLenum>(channel));
    glBindFramebuffer(GL_READ_FRAMEBUFFER, gbuffer.framebuffer());
    glReadPixels(0, 0, gbuffer.width(), gbuffer.height(), c.read_format, c.read_type,
                 reinterpret_cast<void*>(destination));
    glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
}

void check_framebuffer(GLuint framebuffer, const std::string& name) {
    const GLenum status = glCheckNamedFramebufferStatus(framebuffer, GL_FRAMEBUFFER);
    if (status == GL_FRAMEBUFFER_COMPLETE) return;
    char code[16];
    std::snprintf(code, sizeof code, "0x%04X", status);
    throw GlError("framebuffer '" + name + "' is incomplete (status " + code + ")");
}

GBuffer::GBuffer(int width, int height) : width_(width), height_(height) {
    framebuffer_ = Framebuffer::create();
    std::array<GLenum, kGBufferChannels.size()> draw_buffers{};
    for (std::size_t i = 0; i < kGBufferChannels.size(); ++i) {
        textures_[i] = Texture2D::create();
        glTextureStorage2D(textures_[i].id(), 1, kGBufferChannels[i].internal_format, width, height);
        glTextureParameteri(textures_[i].id(), GL_TEXTURE_MIN_FILTER, GL_NEAREST);
        glTextureParameteri(textures_[i].id(), GL_TEXTURE_MAG_FILTER, GL_NEAREST);
        draw_buffers[i] = GL_COLOR_ATTACHMENT0 + static_cast<GLenum>(i);
        glNamedFramebufferTexture(framebuffer_.id(), draw_buffers[i], textures_[i].id(), 0);
    }
    depth_ = Texture2D::create();
    glTextureStorage2D(depth_.id(), 1, GL_DEPTH_COMPONENT24, width, height);
    glNamedFramebufferTexture(framebuffer_.id(), GL_DEPTH_ATTACHMENT, depth_.id(), 0);
    glNamedFramebufferDrawBuffers(framebuffer_.id(), static_cast<GLsizei>(draw_buffers.size()),
                                  draw_buffers.data());
    check_framebuffer(framebuffer_.id(), "G-buffer");
    check_gl("creating the G-buffer");
}

}  // namespace glint::render
