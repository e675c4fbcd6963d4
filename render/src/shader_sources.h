#pragma once
// The GLSL files of render/shaders/, embedded at build time (cmake/embed_shaders.cmake).

#include <span>
#include <string_view>

namespace glint::render {

struct ShaderSource {
    std::string_view name;  // file name, e.g. "material.glsl"
    std::string_view text;
};

std::span<const ShaderSource> embedded_shaders();

/// The text of one embedded file; throws GlError if there is none of that name.
std::string_view shader_source(std::string_view name);

}  // namespace glint::render
