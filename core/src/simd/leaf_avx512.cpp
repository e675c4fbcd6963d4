// The leaf kernel for avx512. Everything defined between the pragmas is compiled for
// avx512f only; shared headers come first, so their inline functions stay baseline x86-64
// (the linker may keep any copy of an inline function: none of them may need avx512f).
#include "leaf_block.h"

#pragma GCC push_options
#pragma GCC target("avx512f")
#include "vfloat_avx512.h"
#include "leaf_kernel.h"

namespace glint::simd {

void intersect_leaf_avx512(const LeafBlock& block, Vec3 o, Vec3 d, float tnear, Hit& best) {
    intersect_leaf_with<VFloat16>(block, o, d, tnear, best);
}

}  // namespace glint::simd
#pragma GCC pop_options
