#pragma once
// Scenes and rays for the benchmarks, loaded once per process and shared by every case.

#include <span>
#include <string>
#include <vector>

#include "glint/flat_scene.h"
#include "glint/ray.h"
#include "glint/scene.h"

namespace glint::bench {

enum class RayKind { primary, reflect, diffuse };
const char* to_string(RayKind kind);

/// A scene with its flattened triangles and its camera's rays of each kind (1280x720).
struct BenchScene {
    std::string name;
    Scene scene;
    FlatScene flat;
    std::vector<Ray> primary, reflect, diffuse;

    const std::vector<Ray>& rays(RayKind kind) const;
};

/// "default" or "dragon-room:N"; cached. Throws if the dragons are not fetched.
const BenchScene& bench_scene(const std::string& name);

/// A case's rays and their hits by the serial reference, traced once before any timing:
/// every case that times Glint's tracer checks its last frame's hits against them, so that
/// no number comes from a build whose answers changed.
struct CheckedRays {
    CheckedRays(const BenchScene& scene, RayKind kind);
    /// Whether `hits` are the reference's, bit for bit.
    bool match(std::span<const Hit> hits) const;

    const std::vector<Ray>& rays;
    std::vector<Hit> reference;
};

}  // namespace glint::bench
