// The kernels for the scalar path, one lane at a time.
#include "vfloat_scalar.h"
#include "filter_kernel.h"
#include "leaf_kernel.h"
#include "ray_io_kernel.h"

namespace glint::simd {

Kernels kernels_scalar() {
    return {.lanes = VFloat1::kWidth,
            .partition = partition_rays_with<VFloat1>,
            .split = split_rays_with<VFloat1>,
            .split_sides = split_sides_with<VFloat1>,
            .split_place = split_place_with<VFloat1>,
            .leaf = intersect_leaf_with<VFloat1>,
            .leaf_triangle_lanes = intersect_leaf_triangle_lanes_with<VFloat1>,
            .load_rays = load_rays_with<VFloat1>,
            .finish_hits = finish_hits_with<VFloat1>};
}

}  // namespace glint::simd
