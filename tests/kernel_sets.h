#pragma once
// The sets of SIMD kernels the tests run the tracer's kernels and the tracer with: every
// ISA's that this CPU has and, where it has AVX2, the kernels at AVX-512's 16 lanes on pairs
// of AVX2 vectors (vfloat_pair.h). The kernels are written once for every width, and the
// hosts that run the tests seldom have AVX-512: without the pairs, the 16-lane code of the
// filters, the leaves and the ray passes (their masked tails, side words and lane rules)
// would run only where the CPU has it.

#include <string>
#include <vector>

#include "simd/kernels.h"

namespace glint::testing {

struct KernelSet {
    std::string name;  // the ISA's, or "avx2 x2" for the pairs
    simd::Kernels kernels;
};

/// The kernel sets above: the ISAs', narrowest first, then the pairs.
std::vector<KernelSet> kernel_sets();

/// The 16-lane kernels on pairs of AVX2 vectors; call only where the CPU has AVX2.
simd::Kernels sixteen_lanes_on_avx2();

}  // namespace glint::testing
