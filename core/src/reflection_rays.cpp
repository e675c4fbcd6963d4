#include "glint/reflection_rays.h"

#include <cmath>

#include "glint/camera_matrices.h"
#include "glint/camera_rays.h"
#include "glint/half.h"

namespace glint {

namespace {

float unorm16_to_signed(std::uint16_t v) { return static_cast<float>(v) / 65535.0f * 2.0f - 1.0f; }

}  // namespace

void gbuffer_reflection_rays(const GBufferView& gbuffer, const Camera& camera,
                             Interlace interlace, RayBatch& out) {
    out.clear();
    const CameraBasis basis = make_camera_basis(camera);
    const auto every = static_cast<std::size_t>(interlace.every < 1 ? 1 : interlace.every);
    const auto phase = static_cast<std::size_t>(interlace.phase) % every;
    const std::size_t pixels =
        static_cast<std::size_t>(gbuffer.width) * static_cast<std::size_t>(gbuffer.height);
    for (std::size_t pixel = phase; pixel < pixels; pixel += every) {
        const std::uint16_t* n = &gbuffer.normals[4 * pixel];
        if (n[3] < 32768) continue;  // the reflectivity bit
        const float depth = half_to_float(gbuffer.positions[3 * pixel + 2]);
        Vec3 normal = normalize({unorm16_to_signed(n[0]), unorm16_to_signed(n[1]),
                                 unorm16_to_signed(n[2])});
        // NaN fails `depth < 0`: only points in front of the camera trace.
        if (!(depth < 0) || !std::isfinite(depth) || !is_finite(normal)) continue;

        const int x = static_cast<int>(pixel % static_cast<std::size_t>(gbuffer.width));
        const int y = static_cast<int>(pixel / static_cast<std::size_t>(gbuffer.width));
        const Vec3 p = view_pixel_direction(basis, x, y, gbuffer.width, gbuffer.height) * -depth;
        const Vec3 direction = p - normal * (2.0f * dot(p, normal));
        const Vec3 toward_eye = dot(normal, p) > 0 ? -normal : normal;
        const Vec3 origin = p + toward_eye * (-depth * kGBufferOriginOffset);

        Ray ray;
        ray.origin = view_to_world_point(basis, origin);
        ray.direction = view_to_world_direction(basis, direction);
        ray.tnear = 0.0f;
        ray.tfar = kInfinity;
        ray.id = static_cast<std::uint32_t>(pixel);
        out.rays.push_back(ray);
        out.surface_points.push_back(view_to_world_point(basis, p));
    }
}

Ray reflected_ray(const FlatScene& scene, const Ray& ray, const Hit& hit) {
    const FullTriangle tri = scene.full(hit.prim);
    const Vec3 d = ray.direction;
    Vec3 ng = normalize(tri.ng);
    if (dot(ng, d) > 0) ng = -ng;  // geometric normal on the incoming side
    const Vec3 n = hit_normal(tri, hit);
    Ray r;
    r.origin = hit_position(tri, hit) + ng * kSecondaryOffset;
    r.direction = d - n * (2.0f * dot(d, n));
    r.tnear = 0.0f;
    r.tfar = kInfinity;
    r.id = ray.id;
    return r;
}

void next_bounce_rays(const FlatScene& scene, const RayBatch& batch, std::span<const Hit> hits,
                      RayBatch& out) {
    out.clear();
    for (std::size_t i = 0; i < batch.rays.size(); ++i) {
        const Hit& hit = hits[i];
        if (!hit.is_hit()) continue;
        // Written so that a NaN reflectivity counts as not reflective.
        if (!(scene.materials[scene.material(hit.prim)].reflectivity > 0)) continue;
        out.rays.push_back(reflected_ray(scene, batch.rays[i], hit));
        out.surface_points.push_back(batch.surface_points[i]);
    }
}

}  // namespace glint
