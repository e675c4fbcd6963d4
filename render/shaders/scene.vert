// The scene's triangles, flattened to world space on the CPU every frame; used by the
// G-buffer pass and the final pass.

layout(location = 0) in vec3 a_position;  // world space
layout(location = 1) in vec3 a_normal;    // world space, unit length
layout(location = 2) in vec2 a_texcoord;

uniform mat4 u_view;
uniform mat4 u_projection;

out vec3 v_world_position;
out vec3 v_world_normal;
out vec3 v_view_position;
out vec3 v_view_normal;
out vec2 v_texcoord;

void main() {
    vec4 view_position = u_view * vec4(a_position, 1.0);
    v_world_position = a_position;
    v_world_normal = a_normal;
    v_view_position = view_position.xyz;
    v_view_normal = mat3(u_view) * a_normal;  // the view matrix is a rotation and a shift
    v_texcoord = a_texcoord;
    gl_Position = u_projection * view_position;
}
