#include "glint/scene.h"

#include <stdexcept>
#include <string>
#include <unordered_map>

namespace glint {

std::size_t Scene::triangle_count() const {
    std::size_t count = 0;
    for (const Instance& inst : instances) {
        if (inst.mesh < meshes.size()) count += meshes[inst.mesh].faces.size();
    }
    return count;
}

void validate(const Scene& scene) {
    const std::string where = scene.name.empty() ? "scene" : "scene '" + scene.name + "'";
    for (std::size_t m = 0; m < scene.meshes.size(); ++m) {
        const Mesh& mesh = scene.meshes[m];
        const std::string what = where + ", mesh " + std::to_string(m);
        if (mesh.normals.size() != mesh.positions.size() ||
            mesh.texcoords.size() != mesh.positions.size()) {
            throw std::invalid_argument(what + ": normals/texcoords do not match the positions");
        }
        for (const Vec3& p : mesh.positions) {
            if (!is_finite(p)) throw std::invalid_argument(what + ": a vertex is not finite");
        }
        for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
            for (std::uint32_t index : mesh.faces[f]) {
                if (index >= mesh.positions.size()) {
                    throw std::invalid_argument(what + ": face " + std::to_string(f) +
                                                " uses vertex " + std::to_string(index) +
                                                " of " + std::to_string(mesh.positions.size()));
                }
            }
        }
    }
    for (std::size_t i = 0; i < scene.instances.size(); ++i) {
        const Instance& inst = scene.instances[i];
        if (inst.mesh >= scene.meshes.size() || inst.material >= scene.materials.size()) {
            throw std::invalid_argument(where + ": instance " + std::to_string(i) +
                                        " names a missing mesh or material");
        }
        if (!inst.transform.allFinite()) {
            throw std::invalid_argument(where + ": instance " + std::to_string(i) +
                                        " has a non-finite transform");
        }
    }
    const std::size_t triangles = scene.triangle_count();
    if (triangles == 0) throw std::invalid_argument(where + " has no triangles");
    // Ids are 32-bit and kMissPrim (2^32 - 1) marks a miss.
    if (triangles >= 0xFFFFFFFFu) throw std::invalid_argument(where + " has too many triangles");
}

namespace {

struct Vec3Key {
    float x, y, z;
    bool operator==(const Vec3Key&) const = default;
};
struct Vec3KeyHash {
    std::size_t operator()(const Vec3Key& k) const {
        const auto bits = [](float f) {
            // +0 and -0 compare equal, so they must hash equal.
            return std::hash<float>{}(f == 0.0f ? 0.0f : f);
        };
        return bits(k.x) * 73856093u ^ bits(k.y) * 19349663u ^ bits(k.z) * 83492791u;
    }
};

}  // namespace

void compute_smooth_normals(Mesh& mesh) {
    for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
        for (std::uint32_t index : mesh.faces[f]) {
            if (index >= mesh.positions.size()) {
                throw std::invalid_argument("face " + std::to_string(f) + " uses vertex " +
                                            std::to_string(index) + " of " +
                                            std::to_string(mesh.positions.size()));
            }
        }
    }
    // Group vertices by exact position, accumulate area-weighted face normals per group.
    std::unordered_map<Vec3Key, std::uint32_t, Vec3KeyHash> group_of_position;
    std::vector<std::uint32_t> group(mesh.positions.size());
    for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
        const Vec3 p = mesh.positions[i];
        const auto [it, inserted] = group_of_position.try_emplace(
            Vec3Key{p.x, p.y, p.z}, static_cast<std::uint32_t>(group_of_position.size()));
        group[i] = it->second;
    }
    std::vector<Vec3> sum(group_of_position.size());
    for (const auto& face : mesh.faces) {
        const Vec3 p0 = mesh.positions[face[0]];
        const Vec3 n = cross(mesh.positions[face[1]] - p0, mesh.positions[face[2]] - p0);
        for (std::uint32_t index : face) sum[group[index]] = sum[group[index]] + n;
    }
    mesh.normals.resize(mesh.positions.size());
    for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
        const Vec3 n = normalize(sum[group[i]]);
        // A vertex used only by zero-area faces gets an arbitrary but valid normal.
        mesh.normals[i] = (n.x == 0 && n.y == 0 && n.z == 0) ? Vec3{0, 1, 0} : n;
    }
}

}  // namespace glint
