#include "glint/camera_rays.h"

#include "glint/reflection_rays.h"
#include "glint/splitmix.h"

#include <cmath>
#include <numbers>

namespace glint {

CameraBasis make_camera_basis(const Camera& camera) {
    CameraBasis b;
    b.eye = camera.eye;
    b.forward = normalize(camera.target - camera.eye);
    b.right = normalize(cross(b.forward, camera.up));
    b.up = cross(b.right, b.forward);
    b.tan_half_fov = std::tan(camera.fov_deg * (std::numbers::pi_v<float> / 360.0f));
    b.aspect = static_cast<float>(camera.width) / static_cast<float>(camera.height);
    return b;
}

Ray camera_ray(const CameraBasis& b, const Camera& camera, int px, int py) {
    const float sx = (2.0f * (static_cast<float>(px) + 0.5f) / static_cast<float>(camera.width) -
                      1.0f) * b.tan_half_fov * b.aspect;
    const float sy = (1.0f - 2.0f * (static_cast<float>(py) + 0.5f) /
                                 static_cast<float>(camera.height)) * b.tan_half_fov;
    Ray r;
    r.origin = b.eye;
    r.direction = normalize(b.forward + b.right * sx + b.up * sy);
    r.tnear = camera.tnear;
    r.tfar = kInfinity;
    r.id = static_cast<std::uint32_t>(py) * static_cast<std::uint32_t>(camera.width) +
           static_cast<std::uint32_t>(px);
    return r;
}

std::vector<Ray> camera_rays(const Camera& camera) {
    const CameraBasis basis = make_camera_basis(camera);
    std::vector<Ray> rays;
    rays.reserve(static_cast<std::size_t>(camera.width) * static_cast<std::size_t>(camera.height));
    for (int y = 0; y < camera.height; ++y) {
        for (int x = 0; x < camera.width; ++x) rays.push_back(camera_ray(basis, camera, x, y));
    }
    return rays;
}

Vec3 hit_position(const FullTriangle& tri, const Hit& hit) {
    const float w = 1.0f - hit.u - hit.v;
    return tri.v0 * w + tri.v1 * hit.u + tri.v2 * hit.v;
}

Vec3 hit_normal(const FullTriangle& tri, const Hit& hit) {
    const float w = 1.0f - hit.u - hit.v;
    return normalize(tri.n0 * w + tri.n1 * hit.u + tri.n2 * hit.v);
}

namespace {

float uniform01(std::uint64_t& state) {  // [0, 1) with 24 random bits
    return static_cast<float>(splitmix64(state) >> 40) * (1.0f / 16777216.0f);
}

// Cosine-weighted direction about the unit normal n (Malley's method).
Vec3 cosine_sample(Vec3 n, float r1, float r2) {
    const float phi = 2.0f * std::numbers::pi_v<float> * r1;
    const float radius = std::sqrt(r2);
    const float x = radius * std::cos(phi), y = radius * std::sin(phi);
    const float z = std::sqrt(std::fmax(0.0f, 1.0f - r2));
    // Orthonormal basis about n (Duff et al. 2017, "Building an orthonormal basis, revisited").
    const float sign = std::copysign(1.0f, n.z);
    const float a = -1.0f / (sign + n.z);
    const float b = n.x * n.y * a;
    const Vec3 t{1.0f + sign * n.x * n.x * a, sign * b, -sign * n.x};
    const Vec3 bt{b, sign + n.y * n.y * a, -n.y};
    return normalize(t * x + bt * y + n * z);
}

}  // namespace

std::vector<Ray> secondary_rays(const FlatScene& scene, std::span<const Ray> primary,
                                std::span<const Hit> hits, SecondaryKind kind,
                                std::uint64_t seed) {
    std::vector<Ray> out;
    for (std::size_t i = 0; i < primary.size() && i < hits.size(); ++i) {
        const Hit& hit = hits[i];
        if (!hit.is_hit()) continue;
        const FullTriangle tri = scene.full(hit.prim);
        if (!(scene.materials[tri.material].reflectivity > 0)) continue;
        Ray r;
        if (kind == SecondaryKind::reflect) {
            r = reflected_ray(scene, primary[i], hit);
        } else {
            const Vec3 d = primary[i].direction;
            Vec3 ng = normalize(tri.ng);
            if (dot(ng, d) > 0) ng = -ng;  // geometric normal on the incoming side
            const Vec3 n = hit_normal(tri, hit);
            std::uint64_t state = seed ^ (0xD1B54A32D192ED03ull * (primary[i].id + 1ull));
            const float r1 = uniform01(state), r2 = uniform01(state);
            r.origin = hit_position(tri, hit) + ng * kSecondaryOffset;
            r.direction = cosine_sample(dot(n, ng) < 0 ? -n : n, r1, r2);
            r.tnear = 0.0f;
            r.tfar = kInfinity;
        }
        r.id = static_cast<std::uint32_t>(out.size());
        out.push_back(r);
    }
    return out;
}

}  // namespace glint
