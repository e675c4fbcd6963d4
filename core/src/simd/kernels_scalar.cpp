// The kernels for the scalar path, one lane at a time.
#include "vfloat_scalar.h"
#include "filter_kernel.h"
#include "leaf_kernel.h"
#include "ray_io_kernel.h"

namespace glint::simd {

Kernels kernels_scalar() {
    return {partition_rays_with<VFloat1>, split_rays_with<VFloat1>,
            intersect_leaf_with<VFloat1>,
            load_rays_with<VFloat1>, finish_hits_with<VFloat1>};
}

}  // namespace glint::simd
