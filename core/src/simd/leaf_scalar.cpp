#include "leaf_block.h"
#include "vfloat_scalar.h"
#include "leaf_kernel.h"

namespace glint::simd {

void intersect_leaf_scalar(const LeafBlock& block, Vec3 o, Vec3 d, float tnear, Hit& best) {
    intersect_leaf_with<VFloat1>(block, o, d, tnear, best);
}

}  // namespace glint::simd
