#include "glint/triangle_grid.h"

#include <algorithm>
#include <cfloat>
#include <cmath>

namespace glint {

TriangleGrid TriangleGrid::covering(const Aabb& box) {
    TriangleGrid grid;
    if (box.empty()) return grid;
    grid.origin = box.lo;
    double extent = 0, magnitude = 0;
    for (int axis = 0; axis < 3; ++axis) {
        extent = std::max(extent, double(box.hi[axis]) - double(box.lo[axis]));
        magnitude = std::max({magnitude, std::fabs(double(box.lo[axis])),
                              std::fabs(double(box.hi[axis]))});
    }
    // kSteps - 1 steps span the box, so that rounding cannot push its far side off the grid.
    // The step stays a normal float with a finite inverse for any box, flat or huge.
    const double step = std::clamp(extent / (kSteps - 1), 1e-30, double(FLT_MAX) / 4);
    grid.step = static_cast<float>(step);
    grid.inv_step = static_cast<float>(1.0 / grid.step);
    // Quantising rounds x - origin (exact for nearby values, else within 2^-24 of the
    // extent) and its product with inv_step: together under 0.02 of a step, since a
    // coordinate is at most kSteps steps. world_box rounds a product and a sum: half a float
    // ulp of the magnitude each. The slack is four times both.
    grid.slack = static_cast<float>(step / 16 + std::min(magnitude, double(FLT_MAX) / 4) *
                                                    std::ldexp(1.0, -21));
    return grid;
}

}  // namespace glint
