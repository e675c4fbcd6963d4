#pragma once
// The one shading model of Glint, shared by the CPU reference renderer and the GL material
// shader (render/shaders/material.glsl mirrors shade() line for line; change both together).
//
//   colour = base * (ambient + (1 - ambient) * max(0, n . l)),  l = unit vector to the light
//
// n is the shading normal turned to face the viewer (or the incoming ray), so surfaces are
// lit on both sides. There are no shadows: the rasterizer has none either. A reflective
// surface shows mix(colour, reflection, reflectivity), where the reflection is the colour
// the reflected ray sees (the background when it leaves the scene).

#include <cstdint>

#include "glint/vec.h"

namespace glint {

/// The share of the base colour that every surface shows whatever the light.
inline constexpr float kAmbient = 0.15f;

/// Direct lighting of a surface point; `facing_normal` is unit length, on the viewer's side.
Vec3 shade(Vec3 base_color, Vec3 position, Vec3 facing_normal, Vec3 light_position);

/// The normal n turned to the side the direction `incoming` arrives from.
inline Vec3 face_toward(Vec3 n, Vec3 incoming) { return dot(n, incoming) > 0 ? -n : n; }

/// a + (b - a) * s per channel: GLSL's mix().
inline Vec3 mix(Vec3 a, Vec3 b, float s) { return a + (b - a) * s; }

/// sRGB transfer functions (IEC 61966-2-1), as GL applies them to GL_SRGB8 render targets.
float linear_to_srgb(float linear);
float srgb_to_linear(float srgb);
/// A linear value in [0, 1] (clamped) as the nearest 8-bit sRGB code.
std::uint8_t encode_srgb8(float linear);
/// An 8-bit sRGB code back to linear.
float decode_srgb8(std::uint8_t code);

}  // namespace glint
