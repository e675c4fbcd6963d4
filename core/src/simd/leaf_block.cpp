#include "leaf_block.h"

#include <stdexcept>

namespace glint::simd {

void LeafBlock::gather(const FlatScene& scene, std::span<const Triangle> triangles) {
    count = triangles.size();
    padded = (count + kMaxLanes - 1) / kMaxLanes * kMaxLanes;
    for (auto& lane : lanes) lane.assign(padded, 0.0f);
    ids.assign(padded, kMissPrim);
    for (std::size_t i = 0; i < count; ++i) {
        const std::uint32_t id = triangles[i].id;
        const FullTriangle& t = scene.full[id];
        const Vec3 values[4] = {t.v0, t.e1, t.e2, t.ng};
        for (int k = 0; k < 4; ++k) {
            lanes[3 * k + 0][i] = values[k].x;
            lanes[3 * k + 1][i] = values[k].y;
            lanes[3 * k + 2][i] = values[k].z;
        }
        ids[i] = id;
    }
}

LeafKernel leaf_kernel(Isa isa) {
    switch (isa) {
        case Isa::scalar: return intersect_leaf_scalar;
        case Isa::sse4: return intersect_leaf_sse4;
        case Isa::avx2: return intersect_leaf_avx2;
        case Isa::avx512: return intersect_leaf_avx512;
        case Isa::automatic: break;
    }
    throw std::invalid_argument("leaf_kernel: resolve the ISA first");
}

}  // namespace glint::simd
