// The kernels for avx512. Everything defined between the pragmas is compiled for avx512f
// only; shared headers come first, so their inline functions stay baseline x86-64 (the
// linker may keep any copy of an inline function: none of them may need avx512f).
#include <cstring>

#include "glint/ray_box.h"
#include "kernels.h"

#pragma GCC push_options
#pragma GCC target("avx512f")
// GCC 12's avx512fintrin.h trips its own -W(maybe-)uninitialized in _mm512_min_ps and
// _mm512_max_ps (GCC bug 105593, fixed in GCC 13).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#include "vfloat_avx512.h"
#include "kernel_table.h"

namespace glint::simd {

Kernels kernels_avx512() { return kernel_table<VFloat16>(triangle_kernels_avx512()); }

}  // namespace glint::simd
#pragma GCC diagnostic pop
#pragma GCC pop_options
