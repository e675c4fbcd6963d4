// The kernels for sse4. Everything defined between the pragmas is compiled for sse4.1
// only; shared headers come first, so their inline functions stay baseline x86-64 (the
// linker may keep any copy of an inline function: none of them may need sse4.1).
#include <cstring>

#include "glint/ray_box.h"
#include "kernels.h"

#pragma GCC push_options
#pragma GCC target("sse4.1")
#include "vfloat_sse4.h"
#include "filter_kernel.h"
#include "leaf_kernel.h"
#include "ray_io_kernel.h"

namespace glint::simd {

Kernels kernels_sse4() {
    return {.lanes = VFloat4::kWidth,
            .partition = partition_rays_with<VFloat4>,
            .split = split_rays_with<VFloat4>,
            .split_sides = split_sides_with<VFloat4>,
            .split_place = split_place_with<VFloat4>,
            .leaf = intersect_leaf_with<VFloat4>,
            .leaf_triangle_lanes = intersect_leaf_triangle_lanes_with<VFloat4>,
            .load_rays = load_rays_with<VFloat4>,
            .finish_hits = finish_hits_with<VFloat4>};
}

}  // namespace glint::simd
#pragma GCC pop_options
