#pragma once
// IEEE 754 binary16, as OpenGL stores GL_HALF_FLOAT (RGB16F G-buffer positions, packed
// texcoords). Conversions are exact (half to float) or round to nearest even (float to half).

#include <cstdint>

namespace glint {

float half_to_float(std::uint16_t h);
std::uint16_t float_to_half(float f);

}  // namespace glint
