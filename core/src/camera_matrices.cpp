#include "glint/camera_matrices.h"

namespace glint {

Eigen::Matrix4f view_matrix(const Camera& camera) {
    const CameraBasis b = make_camera_basis(camera);
    Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
    const Vec3 rows[3] = {b.right, b.up, -b.forward};
    for (int r = 0; r < 3; ++r) {
        m(r, 0) = rows[r].x;
        m(r, 1) = rows[r].y;
        m(r, 2) = rows[r].z;
        m(r, 3) = -dot(rows[r], b.eye);
    }
    return m;
}

Eigen::Matrix4f projection_matrix(const Camera& camera) {
    const CameraBasis b = make_camera_basis(camera);
    Eigen::Matrix4f m = Eigen::Matrix4f::Zero();
    m(0, 0) = 1.0f / (b.tan_half_fov * b.aspect);
    m(1, 1) = 1.0f / b.tan_half_fov;
    m(2, 2) = -(kFarPlane + kNearPlane) / (kFarPlane - kNearPlane);
    m(2, 3) = -2.0f * kFarPlane * kNearPlane / (kFarPlane - kNearPlane);
    m(3, 2) = -1.0f;
    return m;
}

Vec3 view_to_world_direction(const CameraBasis& b, Vec3 d) {
    return b.right * d.x + b.up * d.y - b.forward * d.z;
}

Vec3 view_to_world_point(const CameraBasis& b, Vec3 p) {
    return b.eye + view_to_world_direction(b, p);
}

Vec3 view_pixel_direction(const CameraBasis& b, int x, int y, int width, int height) {
    const float ndc_x = 2.0f * (static_cast<float>(x) + 0.5f) / static_cast<float>(width) - 1.0f;
    const float ndc_y = 2.0f * (static_cast<float>(y) + 0.5f) / static_cast<float>(height) - 1.0f;
    return {ndc_x * b.tan_half_fov * b.aspect, ndc_y * b.tan_half_fov, -1.0f};
}

}  // namespace glint
