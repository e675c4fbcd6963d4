// The leaf kernel for sse4. Everything defined between the pragmas is compiled for
// sse4.1 only; shared headers come first, so their inline functions stay baseline x86-64
// (the linker may keep any copy of an inline function: none of them may need sse4.1).
#include "leaf_block.h"

#pragma GCC push_options
#pragma GCC target("sse4.1")
#include "vfloat_sse4.h"
#include "leaf_kernel.h"

namespace glint::simd {

void intersect_leaf_sse4(const LeafBlock& block, Vec3 o, Vec3 d, float tnear, Hit& best) {
    intersect_leaf_with<VFloat4>(block, o, d, tnear, best);
}

}  // namespace glint::simd
#pragma GCC pop_options
