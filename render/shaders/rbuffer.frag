// R-buffer pass: the hit shaded by the material shader; with several bounces, mixed with the
// next bounce's R-buffer (drawn before this one) by the hit material's reflectivity.

in vec3 v_hit;
in vec3 v_normal;

uniform sampler2D u_next_bounce;  // GL_SRGB8: texelFetch returns linear values
uniform bool u_has_next_bounce;

out vec4 frag_color;

void main() {
    vec3 color = shade(u_base_color, v_hit, normalize(v_normal), u_light_position);
    if (u_has_next_bounce && u_reflectivity > 0.0) {
        vec3 next = texelFetch(u_next_bounce, ivec2(gl_FragCoord.xy), 0).rgb;
        color = mix(color, next, u_reflectivity);
    }
    frag_color = vec4(color, 1.0);  // the sRGB target encodes it
}
