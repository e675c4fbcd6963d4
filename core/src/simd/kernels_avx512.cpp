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
#include "filter_kernel.h"
#include "leaf_kernel.h"
#include "ray_io_kernel.h"

namespace glint::simd {

Kernels kernels_avx512() {
    return {.lanes = VFloat16::kWidth,
            .partition = partition_rays_with<VFloat16>,
            .split = split_rays_with<VFloat16>,
            .split_sides = split_sides_with<VFloat16>,
            .split_place = split_place_with<VFloat16>,
            .leaf = intersect_leaf_with<VFloat16>,
            .leaf_triangle_lanes = intersect_leaf_triangle_lanes_with<VFloat16>,
            .load_rays = load_rays_with<VFloat16>,
            .finish_hits = finish_hits_with<VFloat16>,
            .triangles = triangle_kernels_avx512()};
}

}  // namespace glint::simd
#pragma GCC diagnostic pop
#pragma GCC pop_options
