// The kernels for avx2. Everything defined between the pragmas is compiled for avx2
// only; shared headers come first, so their inline functions stay baseline x86-64 (the
// linker may keep any copy of an inline function: none of them may need avx2).
#include <cstring>

#include "glint/ray_box.h"
#include "kernels.h"

#pragma GCC push_options
#pragma GCC target("avx2")
#include "vfloat_avx2.h"
#include "kernel_table.h"

namespace glint::simd {

Kernels kernels_avx2() { return kernel_table<VFloat8>(triangle_kernels_avx2()); }

}  // namespace glint::simd
#pragma GCC pop_options
