#include "leaf_case.h"

#include <algorithm>
#include <bit>

#include "bench_scenes.h"
#include "glint/ray.h"

namespace glint::bench {

LeafCase::LeafCase(std::size_t rays, std::size_t triangles) {
    const BenchScene& s = bench_scene("dragon-room:4");
    triangles_ = std::span<const Triangle>(s.flat.triangles).subspan(5000, triangles);
    intersect_ = s.flat.intersect.data();
    prims_ = s.flat.prims.data();
    stream_ = storage_.view(rays);
    for (std::size_t i = 0; i < rays; ++i) {
        const FullTriangle t = s.flat.full(s.flat.prims[triangles_[i % triangles].id]);
        Ray r;
        r.origin = {0.5f, 1.5f, 3.0f};
        const Vec3 centroid = (t.v0 + t.v1 + t.v2) * (1.0f / 3.0f);
        r.direction = (centroid - r.origin) + t.e1 * (0.001f * float(i % 7));
        simd::store_ray(stream_, i, r, static_cast<std::uint32_t>(i));
    }
}

void LeafCase::run(simd::LeafKernel kernel, std::vector<float>& best_t,
                   std::vector<float>& best_prim) const {
    best_t.assign(stream_.size + simd::kMaxLanes, kInfinity);
    best_prim.assign(stream_.size + simd::kMaxLanes, std::bit_cast<float>(kMissPrim));
    kernel(stream_, simd::RayStarts{}, triangles_, intersect_, prims_,
           {best_t.data(), best_prim.data()});
}

}  // namespace glint::bench
