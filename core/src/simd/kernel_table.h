#pragma once
// The kernel table of one vector type: every ray kernel at V's width, with an ISA's
// triangle kernels. Include it, like the kernels' own headers, after the ISA's target
// pragma and its vector type (kernels_<isa>.cpp, and the tests' 16 lanes on AVX2).

#include "filter_kernel.h"
#include "kernels.h"
#include "leaf_kernel.h"
#include "ray_io_kernel.h"

namespace glint::simd {

template <typename V>
Kernels kernel_table(TriangleKernels triangles = kBaselineTriangleKernels) {
    return {.lanes = V::kWidth,
            .partition = partition_rays_with<V>,
            .split = split_rays_with<V>,
            .split_sides = split_sides_with<V>,
            .split_place = split_place_with<V>,
            .leaf = intersect_leaf_with<V>,
            .leaf_triangle_lanes = intersect_leaf_triangle_lanes_with<V>,
            .load_rays = load_rays_with<V>,
            .finish_hits = finish_hits_with<V>,
            .triangles = triangles};
}

}  // namespace glint::simd
