// The kernels for sse4. Everything defined between the pragmas is compiled for sse4.1
// only; shared headers come first, so their inline functions stay baseline x86-64 (the
// linker may keep any copy of an inline function: none of them may need sse4.1).
#include <cstring>

#include "glint/ray_box.h"
#include "kernels.h"

#pragma GCC push_options
#pragma GCC target("sse4.1")
#include "vfloat_sse4.h"
#include "kernel_table.h"

namespace glint::simd {

Kernels kernels_sse4() { return kernel_table<VFloat4>(); }

}  // namespace glint::simd
#pragma GCC pop_options
