// The width-templated kernels at 16 lanes, on pairs of AVX2 vectors (vfloat_pair.h), for
// tests/kernel_sets.h. As in core/src/simd/kernels_avx2.cpp, everything defined between the
// pragmas is compiled for avx2 only, and shared headers come first, so that their inline
// functions stay baseline x86-64.
#include <algorithm>
#include <bit>
#include <cstring>

#include "glint/ray_box.h"
#include "simd/kernels.h"

#pragma GCC push_options
#pragma GCC target("avx2")
#include "simd/vfloat_avx2.h"
#include "vfloat_pair.h"
#include "simd/kernel_table.h"

namespace glint::testing {

simd::Kernels sixteen_lanes_on_avx2() {
    using V = simd::VFloatPair<simd::VFloat8>;
    static_assert(V::kWidth == 16, "AVX-512's width");
    return simd::kernel_table<V>(simd::triangle_kernels_avx2());
}

}  // namespace glint::testing
#pragma GCC pop_options
