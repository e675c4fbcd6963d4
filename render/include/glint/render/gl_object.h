#pragma once
// Move-only owners of GL object names (after Magnum's GL wrappers): each deletes its object
// when it dies, so no path through the renderer, exceptions included, leaks GL objects.
// Objects are created with the GL 4.5 direct-state-access calls, so making one binds nothing.

#include <utility>

#include "glint/render/gl.h"

namespace glint::render {

template <typename Kind>
class GlObject {
public:
    GlObject() = default;
    /// Creates a new object (Kind::create).
    static GlObject create() { return GlObject(Kind::create()); }
    ~GlObject() { reset(); }

    GlObject(GlObject&& other) noexcept : id_(std::exchange(other.id_, 0)) {}
    GlObject& operator=(GlObject&& other) noexcept {
        if (this != &other) {
            reset();
            id_ = std::exchange(other.id_, 0);
        }
        return *this;
    }
    GlObject(const GlObject&) = delete;
    GlObject& operator=(const GlObject&) = delete;

    GLuint id() const { return id_; }
    explicit operator bool() const { return id_ != 0; }
    void reset() {
        if (id_ != 0) Kind::destroy(id_);
        id_ = 0;
    }

private:
    explicit GlObject(GLuint id) : id_(id) {}
    GLuint id_ = 0;
};

namespace gl_kind {
struct Buffer {
    static GLuint create() { GLuint id = 0; glCreateBuffers(1, &id); return id; }
    static void destroy(GLuint id) { glDeleteBuffers(1, &id); }
};
struct Texture2D {
    static GLuint create() { GLuint id = 0; glCreateTextures(GL_TEXTURE_2D, 1, &id); return id; }
    static void destroy(GLuint id) { glDeleteTextures(1, &id); }
};
struct Framebuffer {
    static GLuint create() { GLuint id = 0; glCreateFramebuffers(1, &id); return id; }
    static void destroy(GLuint id) { glDeleteFramebuffers(1, &id); }
};
struct VertexArray {
    static GLuint create() { GLuint id = 0; glCreateVertexArrays(1, &id); return id; }
    static void destroy(GLuint id) { glDeleteVertexArrays(1, &id); }
};
struct TimestampQuery {
    static GLuint create() { GLuint id = 0; glCreateQueries(GL_TIMESTAMP, 1, &id); return id; }
    static void destroy(GLuint id) { glDeleteQueries(1, &id); }
};
struct Program {
    static GLuint create() { return glCreateProgram(); }
    static void destroy(GLuint id) { glDeleteProgram(id); }
};
}  // namespace gl_kind

using Buffer = GlObject<gl_kind::Buffer>;
using Texture2D = GlObject<gl_kind::Texture2D>;
using Framebuffer = GlObject<gl_kind::Framebuffer>;
using VertexArray = GlObject<gl_kind::VertexArray>;
using TimestampQuery = GlObject<gl_kind::TimestampQuery>;
using ProgramObject = GlObject<gl_kind::Program>;

/// A fence: the one GL object that is a pointer, not a name.
class FenceSync {
public:
    FenceSync() = default;
    /// Inserts a fence after every command issued so far.
    static FenceSync insert() {
        FenceSync fence;
        fence.sync_ = glFenceSync(GL_SYNC_GPU_COMMANDS_COMPLETE, 0);
        return fence;
    }
    ~FenceSync() { reset(); }
    FenceSync(FenceSync&& other) noexcept : sync_(std::exchange(other.sync_, nullptr)) {}
    FenceSync& operator=(FenceSync&& other) noexcept {
        if (this != &other) {
            reset();
            sync_ = std::exchange(other.sync_, nullptr);
        }
        return *this;
    }
    FenceSync(const FenceSync&) = delete;
    FenceSync& operator=(const FenceSync&) = delete;

    GLsync get() const { return sync_; }
    explicit operator bool() const { return sync_ != nullptr; }
    void reset() {
        if (sync_) glDeleteSync(sync_);
        sync_ = nullptr;
    }

private:
    GLsync sync_ = nullptr;
};

}  // namespace glint::render
