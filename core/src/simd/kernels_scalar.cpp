// The kernels for the scalar path, one lane at a time.
#include "vfloat_scalar.h"
#include "kernel_table.h"

namespace glint::simd {

Kernels kernels_scalar() { return kernel_table<VFloat1>(); }

}  // namespace glint::simd
