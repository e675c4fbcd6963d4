#include "glint/builtin_scenes.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numbers>
#include <stdexcept>

#include "glint/ascii_ply.h"
#include "glint/model_loader.h"

#ifndef GLINT_SOURCE_MODELS_DIR
#define GLINT_SOURCE_MODELS_DIR "models"
#endif

namespace glint {

namespace {

std::uint32_t add_material(Scene& scene, std::string name, Vec3 color, float reflectivity) {
    scene.materials.push_back({std::move(name), color, {}, reflectivity});
    return static_cast<std::uint32_t>(scene.materials.size() - 1);
}

void add_instance(Scene& scene, Mesh mesh, std::uint32_t material) {
    scene.meshes.push_back(std::move(mesh));
    scene.instances.push_back(
        {static_cast<std::uint32_t>(scene.meshes.size() - 1), material, Eigen::Matrix4f::Identity()});
}

}  // namespace

void append_room(Scene& scene) {
    // The eight corners, as the dragon-room definition numbers them.
    const Vec3 c[8] = {{-4, 0, -4}, {4, 0, -4}, {4, 0, 4}, {-4, 0, 4},
                       {-4, 5, -4}, {4, 5, -4}, {4, 5, 4}, {-4, 5, 4}};
    struct Wall {
        const char* name;
        std::uint32_t a[3], b[3];  // two triangles, corner indices
        Vec3 inward;               // shading normal, facing into the room
        Vec3 color;
    };
    const Wall walls[6] = {
        {"floor", {0, 3, 2}, {0, 2, 1}, {0, 1, 0}, {0.70f, 0.70f, 0.66f}},
        {"ceiling", {4, 5, 6}, {4, 6, 7}, {0, -1, 0}, {0.85f, 0.85f, 0.85f}},
        {"back", {0, 1, 5}, {0, 5, 4}, {0, 0, 1}, {0.30f, 0.40f, 0.75f}},
        {"front", {3, 7, 6}, {3, 6, 2}, {0, 0, -1}, {0.75f, 0.65f, 0.30f}},
        {"left", {0, 4, 7}, {0, 7, 3}, {1, 0, 0}, {0.75f, 0.20f, 0.20f}},
        {"right", {1, 2, 6}, {1, 6, 5}, {-1, 0, 0}, {0.20f, 0.65f, 0.25f}},
    };
    // Each wall is its own mesh, so its flat normal is not averaged with its neighbours';
    // the positions and the triangle order are exactly those above.
    for (const Wall& w : walls) {
        Mesh mesh;
        mesh.name = std::string("room-") + w.name;
        for (const auto* tri : {w.a, w.b}) {
            const auto base = static_cast<std::uint32_t>(mesh.positions.size());
            for (int k = 0; k < 3; ++k) {
                mesh.positions.push_back(c[tri[k]]);
                mesh.normals.push_back(w.inward);
                mesh.texcoords.push_back({mesh.positions.back().x / 8 + 0.5f,
                                          mesh.positions.back().z / 8 + 0.5f});
            }
            mesh.faces.push_back({base, base + 1, base + 2});
        }
        add_instance(scene, std::move(mesh), add_material(scene, w.name, w.color, 0.0f));
    }
}

namespace {

// A tube of radius `tube` around the (p, q) torus knot of scale `scale`, centred at `centre`.
Mesh make_torus_knot(int p, int q, float scale, float tube, Vec3 centre, int segments, int sides) {
    const auto curve = [&](double t) {
        const double r = 2.0 + std::cos(q * t);
        return std::array<double, 3>{r * std::cos(p * t), -std::sin(q * t), r * std::sin(p * t)};
    };
    Mesh mesh;
    mesh.name = "torus-knot";
    const double two_pi = 2.0 * std::numbers::pi;
    for (int i = 0; i < segments; ++i) {
        const double t = two_pi * i / segments, h = 1e-4;
        const auto a = curve(t - h), b = curve(t), c = curve(t + h);
        // Frenet frame from central differences: tangent and binormal.
        const Vec3 tangent = normalize({float(c[0] - a[0]), float(c[1] - a[1]), float(c[2] - a[2])});
        const Vec3 accel{float(c[0] + a[0] - 2 * b[0]), float(c[1] + a[1] - 2 * b[1]),
                         float(c[2] + a[2] - 2 * b[2])};
        const Vec3 binormal = normalize(cross(tangent, accel));
        const Vec3 normal = cross(binormal, tangent);
        const Vec3 centre_line = Vec3{float(b[0]), float(b[1]), float(b[2])} * scale + centre;
        for (int j = 0; j < sides; ++j) {
            const float phi = float(two_pi * j / sides);
            const Vec3 n = normal * std::cos(phi) + binormal * std::sin(phi);
            mesh.positions.push_back(centre_line + n * tube);
            mesh.normals.push_back(normalize(n));
            mesh.texcoords.push_back({float(i) / float(segments), float(j) / float(sides)});
        }
    }
    for (int i = 0; i < segments; ++i) {
        for (int j = 0; j < sides; ++j) {
            const auto at = [&](int a, int b) {
                return static_cast<std::uint32_t>(((a % segments) * sides) + (b % sides));
            };
            mesh.faces.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
            mesh.faces.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
        }
    }
    return mesh;
}

}  // namespace

Scene make_default_scene() {
    Scene scene;
    scene.name = "default";
    // 192 x 12 x 2 = 4,608 triangles.
    add_instance(scene, make_torus_knot(2, 3, 0.42f, 0.16f, {0, 1.6f, 0}, 192, 12),
                 add_material(scene, "chrome", {0.90f, 0.90f, 0.95f}, 0.8f));
    append_room(scene);
    scene.camera.eye = {0, 1.9f, 3.9f};
    scene.camera.target = {0, 1.5f, 0};
    return scene;
}

Scene make_dragon_room(int resolution, const std::filesystem::path& models_dir) {
    if (resolution < 1 || resolution > 4) {
        throw std::runtime_error("dragon-room:" + std::to_string(resolution) +
                                 ": the resolution must be 1 (full) .. 4 (coarsest)");
    }
    const std::filesystem::path file = models_dir / ("dragon_" + std::to_string(resolution) + ".ply");
    if (!std::filesystem::exists(file)) {
        throw std::runtime_error("dragon-room:" + std::to_string(resolution) + " needs " +
                                 file.string() + ": run scripts/fetch-models first");
    }
    const PlyMesh ply = read_ascii_ply(file);

    // Scale so the largest extent is 2, centre in x and z, stand on y = 0: computed in double
    // from the file's decimal coordinates and rounded once to float.
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (const auto& p : ply.vertices) {
        for (int a = 0; a < 3; ++a) {
            lo[a] = std::min(lo[a], p[a]);
            hi[a] = std::max(hi[a], p[a]);
        }
    }
    const double extent = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
    const double s = 2.0 / extent;
    const double cx = (lo[0] + hi[0]) / 2, cz = (lo[2] + hi[2]) / 2;
    Mesh mesh;
    mesh.name = file.filename().string();
    mesh.positions.reserve(ply.vertices.size());
    for (const auto& p : ply.vertices) {
        mesh.positions.push_back(
            {float((p[0] - cx) * s), float((p[1] - lo[1]) * s), float((p[2] - cz) * s)});
    }
    mesh.texcoords.resize(mesh.positions.size());
    mesh.faces = ply.triangles;
    compute_smooth_normals(mesh);

    Scene scene;
    scene.name = "dragon-room:" + std::to_string(resolution);
    add_instance(scene, std::move(mesh), add_material(scene, "dragon", {0.85f, 0.75f, 0.45f}, 0.6f));
    append_room(scene);
    scene.camera.eye = {0, 1.2f, 4};
    scene.camera.target = {0, 0.7f, 0};
    scene.camera.fov_deg = 45;
    scene.camera.width = 1280;
    scene.camera.height = 720;
    scene.camera.tnear = 1e-3f;
    return scene;
}

std::filesystem::path default_models_dir() {
    if (const char* env = std::getenv("GLINT_MODELS"); env && *env) return env;
    return GLINT_SOURCE_MODELS_DIR;
}

std::string builtin_scene_names() { return "default, dragon-room:1 .. dragon-room:4"; }

Scene load_scene(const std::string& spec) {
    if (spec == "default") return make_default_scene();
    if (spec.starts_with("dragon-room")) {
        const std::string rest = spec.substr(std::string("dragon-room").size());
        if (rest.size() == 2 && rest[0] == ':' && rest[1] >= '1' && rest[1] <= '4') {
            return make_dragon_room(rest[1] - '0', default_models_dir());
        }
        throw std::runtime_error("unknown scene '" + spec + "': use dragon-room:1 .. dragon-room:4");
    }
    if (!std::filesystem::exists(spec)) {
        throw std::runtime_error("unknown scene '" + spec + "': not a built-in (" +
                                 builtin_scene_names() + ") and no such file");
    }
    return load_model(spec);
}

}  // namespace glint
