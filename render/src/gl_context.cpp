#include "glint/render/gl_context.h"

#include "glint/render/gl.h"

namespace glint::render {

std::string GlContext::description() const {
    const auto text = [](GLenum name) {
        const auto* s = reinterpret_cast<const char*>(glGetString(name));
        return std::string(s ? s : "?");
    };
    return "OpenGL " + text(GL_VERSION) + " on " + text(GL_RENDERER);
}

}  // namespace glint::render
