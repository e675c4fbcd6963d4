// The kernels for the scalar path, one lane at a time.
#include "vfloat_scalar.h"
#include "filter_kernel.h"
#include "leaf_kernel.h"

namespace glint::simd {

Kernels kernels_scalar() {
    return {filter_rays_with<VFloat1, true>, filter_rays_with<VFloat1, false>,
            intersect_leaf_with<VFloat1>};
}

}  // namespace glint::simd
