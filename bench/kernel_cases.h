#pragma once
// The SIMD kernels alone, per ISA: the leaf on a leaf full of rays (leaf/) and on a leaf of
// few rays in both orientations (leaf-few-rays/), and the split's ray filter (filter/).
// Each checks its answers against the scalar kernel's before it reports.

#include "glint/isa.h"

namespace glint::bench {

/// Registers the kernel cases of one ISA; on a CPU without it they report an error.
void register_kernel_cases(Isa isa);

}  // namespace glint::bench
