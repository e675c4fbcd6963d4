// Final pass: forward shading, each reflective pixel mixed with the R-buffer at its screen
// position (the R-buffer may be smaller: it is sampled with filtering), sRGB encoded here
// so that the output bytes do not depend on the window system's framebuffer format.

in vec3 v_world_position;
in vec3 v_world_normal;

uniform vec3 u_eye;
uniform sampler2D u_reflection;  // the first bounce's R-buffer (GL_SRGB8: sampled as linear)
uniform bool u_reflections;      // false when bounces = 0
uniform vec2 u_output_size;

out vec4 frag_color;

float linear_to_srgb(float c) {  // mirrors glint::linear_to_srgb
    c = clamp(c, 0.0, 1.0);
    return c <= 0.0031308 ? 12.92 * c : 1.055 * pow(c, 1.0 / 2.4) - 0.055;
}

void main() {
    vec3 n = normalize(v_world_normal);
    if (dot(n, u_eye - v_world_position) < 0.0) n = -n;
    vec3 color = shade(u_base_color, v_world_position, n, u_light_position);
    if (u_reflections && u_reflectivity > 0.0) {
        vec3 reflection = texture(u_reflection, gl_FragCoord.xy / u_output_size).rgb;
        color = mix(color, reflection, u_reflectivity);
    }
    frag_color = vec4(linear_to_srgb(color.r), linear_to_srgb(color.g), linear_to_srgb(color.b), 1.0);
}
