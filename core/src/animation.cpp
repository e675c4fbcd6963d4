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

Vec3 mesh_centre(const Mesh& mesh) {
    Vec3 lo = mesh.positions.front(), hi = lo;
    for (const Vec3& p : mesh.positions) {
        lo = min(lo, p);
        hi = max(hi, p);
    }
    return (lo + hi) * 0.5f;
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
    const bool fresh = out.meshes.size() != base.meshes.size() ||
                       out.instances.size() != base.instances.size();
    if (fresh || animation == Animation::wave) {
        if (fresh) {
            out = base;
        } else {
            for (std::size_t m = 0; m < base.meshes.size(); ++m) {
                out.meshes[m].positions = base.meshes[m].positions;
            }
        }
    }
    const float t = static_cast<float>(seconds);
    for (std::size_t i = 0; i < base.instances.size(); ++i) {
        const Instance& source = base.instances[i];
        const Mesh& mesh = base.meshes[source.mesh];
        Instance& target = out.instances[i];
        target.transform = source.transform;
        if (is_room(mesh) || mesh.positions.empty()) continue;
        const Vec3 c = mesh_centre(mesh);
        const Eigen::Vector3f centre(c.x, c.y, c.z);
        Eigen::Affine3f motion = Eigen::Affine3f::Identity();
        switch (animation) {
            case Animation::turn:
                motion = Eigen::Translation3f(centre) *
                         Eigen::AngleAxisf(0.6f * t, Eigen::Vector3f::UnitY()) *
                         Eigen::Translation3f(-centre);
                break;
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
            if (is_room(mesh)) continue;
            Vec3 lo = mesh.positions.front(), hi = lo;
            for (const Vec3& p : mesh.positions) {
                lo = min(lo, p);
                hi = max(hi, p);
            }
            const float size = length(hi - lo);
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
