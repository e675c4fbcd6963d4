#pragma once
// A scene as the application sees it: meshes, materials, and instances whose transforms may
// change every frame. The tracer never sees this: flatten() turns it into triangle arrays.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "glint/vec.h"

namespace glint {

struct Mesh {
    std::string name;
    std::vector<Vec3> positions;
    std::vector<Vec3> normals;    // one per position, unit length
    std::vector<Vec2> texcoords;  // one per position (zero when the file has none)
    std::vector<std::array<std::uint32_t, 3>> faces;
};

struct Material {
    std::string name;
    Vec3 base_color{0.8f, 0.8f, 0.8f};  // linear RGB
    std::string texture_path;           // empty: none
    float reflectivity = 0.0f;          // 0 = diffuse only, 1 = perfect mirror
};

struct Instance {
    std::uint32_t mesh = 0;
    std::uint32_t material = 0;
    Eigen::Matrix4f transform = Eigen::Matrix4f::Identity();  // object to world
};

/// A pinhole camera: eye, look-at target, up vector, vertical field of view, image size.
struct Camera {
    Vec3 eye{0, 1, 4};
    Vec3 target{0, 1, 0};
    Vec3 up{0, 1, 0};
    float fov_deg = 45.0f;
    int width = 1280;
    int height = 720;
    float tnear = 1e-3f;  // where camera rays start
};

struct Scene {
    std::string name;
    std::vector<Mesh> meshes;
    std::vector<Material> materials;
    std::vector<Instance> instances;
    Camera camera;
    /// The one point light of the shading model (glint/shading.h), world space.
    Vec3 light_position{0.0f, 4.5f, 1.0f};
    /// Linear RGB of rays that leave the scene, seen directly or in a reflection.
    Vec3 background{0.02f, 0.02f, 0.03f};

    /// Triangles flatten() produces (instances x faces).
    std::size_t triangle_count() const;
};

/// Throws std::invalid_argument naming the first inconsistency: an index out of range, a
/// non-finite vertex, attribute arrays of the wrong size, or no triangles at all.
void validate(const Scene& scene);

/// Area-weighted smooth vertex normals. Vertices at the same position share a normal, so a
/// mesh whose loader split vertices per face is still shaded smoothly. Throws
/// std::invalid_argument if a face index is out of range.
void compute_smooth_normals(Mesh& mesh);

}  // namespace glint
