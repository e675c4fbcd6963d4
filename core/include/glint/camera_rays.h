#pragma once
// Camera rays and the secondary rays made from their hits.

#include <cstdint>
#include <span>
#include <vector>

#include "glint/flat_scene.h"
#include "glint/ray.h"
#include "glint/scene.h"

namespace glint {

/// The camera's orthonormal frame.
struct CameraBasis {
    Vec3 eye, forward, right, up;
    float tan_half_fov = 0, aspect = 1;
};
CameraBasis make_camera_basis(const Camera& camera);

/// The ray through the centre of pixel (px, py); py = 0 is the top row. Unit direction,
/// tnear = camera.tnear, tfar = +inf.
Ray camera_ray(const CameraBasis& basis, const Camera& camera, int px, int py);

/// One ray per pixel, row by row from the top left; ray ids are pixel indices.
std::vector<Ray> camera_rays(const Camera& camera);

/// Offset of a secondary ray's origin along the geometric normal, on the incoming side.
inline constexpr float kSecondaryOffset = 1e-4f;

enum class SecondaryKind { reflect, diffuse };

/// From each hit of `primary` on a reflective surface (reflectivity > 0): a ray from
/// hit + kSecondaryOffset * geometric normal (on the incoming ray's side), along the incoming
/// direction reflected about the interpolated normal (reflect), or cosine-distributed about
/// that normal turned to the incoming side (diffuse; random numbers from `seed` and the
/// pixel index, so the output does not depend on threads). tnear = 0, tfar = +inf.
std::vector<Ray> secondary_rays(const FlatScene& scene, std::span<const Ray> primary,
                                std::span<const Hit> hits, SecondaryKind kind,
                                std::uint64_t seed);

/// The hit point p = (1-u-v)*v0 + u*v1 + v*v2.
Vec3 hit_position(const FullTriangle& tri, const Hit& hit);
/// The interpolated vertex normal at a hit, normalised.
Vec3 hit_normal(const FullTriangle& tri, const Hit& hit);

}  // namespace glint
