#include "glint/shading.h"

#include <algorithm>
#include <cmath>

namespace glint {

Vec3 shade(Vec3 base_color, Vec3 position, Vec3 facing_normal, Vec3 light_position) {
    const Vec3 to_light = normalize(light_position - position);
    const float diffuse = std::max(dot(facing_normal, to_light), 0.0f);
    return base_color * (kAmbient + (1.0f - kAmbient) * diffuse);
}

float linear_to_srgb(float linear) {
    const float c = std::clamp(linear, 0.0f, 1.0f);
    return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

float srgb_to_linear(float srgb) {
    const float c = std::clamp(srgb, 0.0f, 1.0f);
    return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

std::uint8_t encode_srgb8(float linear) {
    // std::clamp passes NaN through, and lround(NaN) is undefined: map NaN to black first.
    const float value = std::isnan(linear) ? 0.0f : linear_to_srgb(linear);
    return static_cast<std::uint8_t>(std::lround(value * 255.0f));
}

float decode_srgb8(std::uint8_t code) { return srgb_to_linear(static_cast<float>(code) / 255.0f); }

}  // namespace glint
