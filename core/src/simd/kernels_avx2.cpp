// The kernels for avx2. Everything defined between the pragmas is compiled for avx2
// only; shared headers come first, so their inline functions stay baseline x86-64 (the
// linker may keep any copy of an inline function: none of them may need avx2).
#include <cstring>

#include "glint/ray_box.h"
#include "kernels.h"

#pragma GCC push_options
#pragma GCC target("avx2")
#include "vfloat_avx2.h"
#include "filter_kernel.h"
#include "leaf_kernel.h"
#include "ray_io_kernel.h"

namespace glint::simd {

Kernels kernels_avx2() {
    return {.lanes = VFloat8::kWidth,
            .partition = partition_rays_with<VFloat8>,
            .split = split_rays_with<VFloat8>,
            .split_sides = split_sides_with<VFloat8>,
            .split_place = split_place_with<VFloat8>,
            .leaf = intersect_leaf_with<VFloat8>,
            .leaf_triangle_lanes = intersect_leaf_triangle_lanes_with<VFloat8>,
            .load_rays = load_rays_with<VFloat8>,
            .finish_hits = finish_hits_with<VFloat8>,
            .triangles = triangle_kernels_avx2()};
}

}  // namespace glint::simd
#pragma GCC pop_options
