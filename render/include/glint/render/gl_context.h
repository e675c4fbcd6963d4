#pragma once
// Where GL commands go. Two implementations: EglContext (headless, renders only into the
// renderer's own framebuffer objects) and GlfwWindow (a window on an X display). The
// renderer itself needs only a current OpenGL 4.5 core context.

#include <string>

namespace glint::render {

class GlContext {
public:
    virtual ~GlContext() = default;
    /// Makes this context current on the calling thread.
    virtual void make_current() = 0;
    /// Shows the window's back buffer; headless contexts have none and do nothing.
    virtual void present() = 0;
    /// Pixel size of the default framebuffer (0 x 0 when headless).
    virtual int drawable_width() const = 0;
    virtual int drawable_height() const = 0;
    /// "OpenGL 4.5 (Core Profile) Mesa ... on llvmpipe ...", for logs and overlays.
    virtual std::string description() const;
};

}  // namespace glint::render
