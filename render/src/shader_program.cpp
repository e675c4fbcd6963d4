#include "glint/render/shader_program.h"

#include <memory>
#include <string>

#include "glint/render/gl_error.h"
#include "shader_sources.h"

namespace glint::render {

std::string_view shader_source(std::string_view name) {
    for (const ShaderSource& s : embedded_shaders()) {
        if (s.name == name) return s.text;
    }
    throw GlError("no embedded shader named '" + std::string(name) + "'");
}

namespace {

const char* stage_name(GLenum type) {
    switch (type) {
        case GL_VERTEX_SHADER: return "vertex";
        case GL_FRAGMENT_SHADER: return "fragment";
        default: return "shader";
    }
}

// Deletes the shader object once linked or on error; the program keeps what it needs.
class ShaderObject {
public:
    explicit ShaderObject(GLenum type) : id_(glCreateShader(type)) {}
    ~ShaderObject() { glDeleteShader(id_); }
    ShaderObject(const ShaderObject&) = delete;
    ShaderObject& operator=(const ShaderObject&) = delete;
    GLuint id() const { return id_; }

private:
    GLuint id_;
};

std::string info_log(GLuint object, bool is_program) {
    GLint length = 0;
    is_program ? glGetProgramiv(object, GL_INFO_LOG_LENGTH, &length)
               : glGetShaderiv(object, GL_INFO_LOG_LENGTH, &length);
    std::string log(static_cast<std::size_t>(length > 0 ? length : 0), '\0');
    if (length > 0) {
        is_program ? glGetProgramInfoLog(object, length, nullptr, log.data())
                   : glGetShaderInfoLog(object, length, nullptr, log.data());
    }
    while (!log.empty() && (log.back() == '\0' || log.back() == '\n')) log.pop_back();
    return log;
}

}  // namespace

ShaderProgram::ShaderProgram(std::string name, std::initializer_list<ShaderStage> stages)
    : name_(std::move(name)), program_(ProgramObject::create()) {
    std::vector<std::unique_ptr<ShaderObject>> shaders;
    for (const ShaderStage& stage : stages) {
        std::string text = "#version 450 core\n";
        std::string files;
        for (const std::string& part : stage.parts) {
            const bool literal = !part.empty() && part.front() == '\n';
            text += literal ? std::string_view(part) : shader_source(part);
            text += '\n';
            if (!literal) files += (files.empty() ? "" : ", ") + part;
        }
        shaders.push_back(std::make_unique<ShaderObject>(stage.type));
        const GLuint shader = shaders.back()->id();
        const char* source = text.c_str();
        glShaderSource(shader, 1, &source, nullptr);
        glCompileShader(shader);
        GLint ok = GL_FALSE;
        glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
        if (!ok) {
            throw GlError("program '" + name_ + "': the " + stage_name(stage.type) +
                          " shader (" + files + ") does not compile:\n" + info_log(shader, false));
        }
        glAttachShader(program_.id(), shader);
    }
    glLinkProgram(program_.id());
    GLint ok = GL_FALSE;
    glGetProgramiv(program_.id(), GL_LINK_STATUS, &ok);
    for (const auto& s : shaders) glDetachShader(program_.id(), s->id());
    if (!ok) {
        throw GlError("program '" + name_ + "' does not link:\n" + info_log(program_.id(), true));
    }
}

}  // namespace glint::render
