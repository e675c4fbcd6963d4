// The leaf kernel for avx2. Everything defined between the pragmas is compiled for
// avx2 only; shared headers come first, so their inline functions stay baseline x86-64
// (the linker may keep any copy of an inline function: none of them may need avx2).
#include "leaf_block.h"

#pragma GCC push_options
#pragma GCC target("avx2")
#include "vfloat_avx2.h"
#include "leaf_kernel.h"

namespace glint::simd {

void intersect_leaf_avx2(const LeafBlock& block, Vec3 o, Vec3 d, float tnear, Hit& best) {
    intersect_leaf_with<VFloat8>(block, o, d, tnear, best);
}

}  // namespace glint::simd
#pragma GCC pop_options
