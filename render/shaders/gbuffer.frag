// G-buffer pass: view-space normal (remapped to [0, 1], reflectivity bit in alpha) and
// view-space position. The output declarations are generated from the channel table in
// render/src/gbuffer.cpp and come before this text.

in vec3 v_view_position;
in vec3 v_view_normal;

void main() {
    vec3 n = normalize(v_view_normal);
    if (dot(n, v_view_position) > 0.0) n = -n;  // toward the eye, which sits at the origin
    g_normal = vec4(n * 0.5 + 0.5, u_reflectivity > 0.0 ? 1.0 : 0.0);
    g_position = vec4(v_view_position, 1.0);
}
