#pragma once
// A linked GLSL program. Compile and link failures throw GlError carrying the program's
// name, the stage's files and the driver's info log.

#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include "glint/render/gl_object.h"

namespace glint::render {

struct ShaderStage {
    GLenum type = GL_VERTEX_SHADER;
    /// Concatenated after "#version 450 core": embedded file names ("material.glsl"), or
    /// literal GLSL text when the entry starts with a newline (generated declarations).
    std::vector<std::string> parts;
};

class ShaderProgram {
public:
    ShaderProgram(std::string name, std::initializer_list<ShaderStage> stages);

    GLuint id() const { return program_.id(); }
    const std::string& name() const { return name_; }
    void use() const { glUseProgram(program_.id()); }
    /// The location of a uniform, -1 if the program has none of that name (the driver may
    /// drop unused ones; GL ignores writes to -1).
    GLint uniform(const char* uniform_name) const {
        return glGetUniformLocation(program_.id(), uniform_name);
    }

private:
    std::string name_;
    ProgramObject program_;
};

}  // namespace glint::render
