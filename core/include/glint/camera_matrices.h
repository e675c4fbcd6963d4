#pragma once
// The camera as OpenGL sees it. These matrices describe exactly the pixel rays of
// camera_ray(): pixel (x, y) of a w x h target has its centre on the view-space ray
// ((2(x+0.5)/w - 1) * tan(fov/2) * aspect, (2(y+0.5)/h - 1) * tan(fov/2), -1), y counted from
// the bottom row as GL counts it, aspect = camera.width / camera.height.

#include <Eigen/Core>

#include "glint/camera_rays.h"
#include "glint/scene.h"

namespace glint {

/// Near and far planes of the rasterized passes (the room is 8 x 5 x 8 units).
inline constexpr float kNearPlane = 0.01f;
inline constexpr float kFarPlane = 1000.0f;

/// World to view space: right-handed, the camera looks down -z.
Eigen::Matrix4f view_matrix(const Camera& camera);
/// View space to clip space, symmetric perspective.
Eigen::Matrix4f projection_matrix(const Camera& camera);

/// View-space point or direction to world space, written out with the camera basis.
Vec3 view_to_world_point(const CameraBasis& basis, Vec3 p);
Vec3 view_to_world_direction(const CameraBasis& basis, Vec3 d);

/// The view-space direction through the centre of pixel (x, y) of a width x height target,
/// y from the bottom, with z = -1.
Vec3 view_pixel_direction(const CameraBasis& basis, int x, int y, int width, int height);

}  // namespace glint
