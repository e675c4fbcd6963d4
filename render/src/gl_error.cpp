#include "glint/render/gl_error.h"

#include <cstdio>

#include "glint/render/gl.h"

namespace glint::render {

void check_gl(const char* what) {
    GLenum first = glGetError();
    if (first == GL_NO_ERROR) return;
    while (glGetError() != GL_NO_ERROR) {
    }
    char code[16];
    std::snprintf(code, sizeof code, "0x%04X", first);
    throw GlError(std::string("OpenGL error ") + code + " in " + what);
}

}  // namespace glint::render
