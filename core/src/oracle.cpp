#include "glint/oracle.h"

#include <stdexcept>


#include "glint/moller_trumbore.h"
#include "task_sync.h"

namespace glint {

Hit trace_oracle_one(const FlatScene& scene, const Ray& ray) {
    Hit best;
    if (!ray_is_traceable(ray)) return best;
    best.t = ray.tfar;
    // By triangle id, each one's record found through `records`, where the tracers go by
    // record and name it through `prims`: the tests' agreement checks the two tables
    // against each other. The tie rule makes the order immaterial.
    const auto n = static_cast<std::uint32_t>(scene.size());
    for (std::uint32_t id = 0; id < n; ++id) {
        intersect_moller_trumbore(ray.origin, ray.direction, ray.tnear,
                                  scene.intersect[scene.records[id]], id, best);
    }
    if (!best.is_hit()) best = Hit{};
    return best;
}

void trace_oracle(const FlatScene& scene, std::span<const Ray> rays, std::span<Hit> hits) {
    if (hits.size() != rays.size()) throw std::invalid_argument("trace_oracle: size mismatch");
    if (!scene.tables_agree()) {
        throw std::invalid_argument("trace_oracle: the scene's record tables differ in size");
    }
    // Each ray is independent, so running them in parallel cannot change any answer.
    parallel_for_index(rays.size(), [&](std::size_t i) { hits[i] = trace_oracle_one(scene, rays[i]); }, 16);
}

}  // namespace glint
