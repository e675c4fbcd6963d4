// The material shader shared by the R-buffer pass and the final pass, so that a surface looks
// the same seen directly and in a reflection. It mirrors glint::shade() in
// core/src/shading.cpp line for line: change both together.

const float kAmbient = 0.15;

uniform vec3 u_base_color;     // linear RGB
uniform float u_reflectivity;  // 0 .. 1
uniform vec3 u_light_position; // world space

// facing_normal: unit length, on the viewer's side.
vec3 shade(vec3 base_color, vec3 position, vec3 facing_normal, vec3 light_position) {
    vec3 to_light = normalize(light_position - position);
    float diffuse = max(dot(facing_normal, to_light), 0.0);
    return base_color * (kAmbient + (1.0 - kAmbient) * diffuse);
}
