// R-buffer pass: one point per DrawRay record (core/include/glint/draw_ray.h), placed on the
// pixel of the reflective surface it belongs to.

layout(location = 0) in vec3 a_origin;    // world-space point of the reflective pixel
layout(location = 1) in vec3 a_hit;       // world-space hit point
layout(location = 2) in vec3 a_normal;    // signed normalized 10:10:10, toward the ray
layout(location = 3) in vec2 a_texcoord;  // two halves

uniform mat4 u_view_projection;  // of the camera the G-buffer was drawn with

out vec3 v_hit;
out vec3 v_normal;
out vec2 v_texcoord;

void main() {
    v_hit = a_hit;
    v_normal = a_normal;
    v_texcoord = a_texcoord;
    gl_Position = u_view_projection * vec4(a_origin, 1.0);
    gl_PointSize = 1.0;
}
