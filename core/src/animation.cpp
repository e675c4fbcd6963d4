#include "glint/animation.h"

#include <array>
#include <cmath>

#include <Eigen/Geometry>

namespace glint {

namespace {

constexpr std::array<std::pair<Animation, std::string_view>, 4> kNames = {{
    {Animation::none, "none"}, {Animation::turn, "turn"}, {Animation::wave, "wave"},
    {Animation::orbit, "orbit"}}};

bool is_room(const Mesh& mesh) { return mesh.name.rfind("room-", 0) == 0; }

struct Bounds {
    Vec3 lo, hi;
};

Bounds mesh_bounds(const Mesh& mesh) {
    Bounds b{mesh.positions.front(), mesh.positions.front()};
    for (const Vec3& p : mesh.positions) {
        b.lo = min(b.lo, p);
        b.hi = max(b.hi, p);
    }
    return b;
}

}  // namespace

std::optional<Animation> parse_animation(std::string_view name) {
    for (const auto& [value, text] : kNames) {
        if (text == name) return value;
    }
    return std::nullopt;
}

std::string_view to_string(Animation animation) {
    for (const auto& [value, text] : kNames) {
        if (value == animation) return text;
    }
    return "?";
}

std::string animation_names() { return "none, turn, wave, orbit"; }

void animate(const Scene& base, Animation animation, double seconds, Scene& out) {
    // Only transforms (turn, orbit) or moving meshes' positions (wave) change from call to
    // call; every one of them is rewritten below, so a copy is needed only the first time.
    if (out.meshes.size() != base.meshes.size() || out.instances.size() != base.instances.size()) {
        out = base;
    }
    const float t = static_cast<float>(seconds);
    for (std::size_t i = 0; i < base.instances.size(); ++i) {
        const Instance& source = base.instances[i];
        const Mesh& mesh = base.meshes[source.mesh];
        Instance& target = out.instances[i];
        target.transform = source.transform;
        if (is_room(mesh) || mesh.positions.empty()) continue;
        Eigen::Affine3f motion = Eigen::Affine3f::Identity();
        switch (animation) {
            case Animation::turn: {
                const Bounds bounds = mesh_bounds(mesh);
                const Vec3 c = (bounds.lo + bounds.hi) * 0.5f;
                const Eigen::Vector3f centre(c.x, c.y, c.z);
                motion = Eigen::Translation3f(centre) *
                         Eigen::AngleAxisf(0.6f * t, Eigen::Vector3f::UnitY()) *
                         Eigen::Translation3f(-centre);
                break;
            }
            case Animation::orbit:
                motion = Eigen::Translation3f(1.5f * std::sin(0.5f * t), 0.25f * (1 - std::cos(t)),
                                              1.0f * (std::cos(0.5f * t) - 1.0f));
                break;
            case Animation::none:
            case Animation::wave:
                break;
        }
        target.transform = motion.matrix() * source.transform;
    }
    if (animation == Animation::wave) {
        for (std::size_t m = 0; m < base.meshes.size(); ++m) {
            const Mesh& mesh = base.meshes[m];
            if (is_room(mesh) || mesh.positions.empty()) continue;
            const Bounds bounds = mesh_bounds(mesh);
            const float size = length(bounds.hi - bounds.lo);
            const float amplitude = 0.02f * size, wavelength = 0.5f * size;
            for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
                const Vec3 p = mesh.positions[v];
                const float phase = 6.2831853f * (p.x + p.y) / wavelength - 3.0f * t;
                out.meshes[m].positions[v] = p + mesh.normals[v] * (amplitude * std::sin(phase));
            }
        }
    }
}

}  // namespace glint
