#pragma once
// The task-parallel tracer with its kernels given rather than chosen by DacrtOptions::isa:
// trace_dacrt resolves the ISA and calls this, and tests call it with kernel sets no ISA
// names (16 lanes on a CPU without AVX-512: tests/kernel_sets.h).

#include <span>

#include "glint/dacrt.h"
#include "simd/kernels.h"

namespace glint {

/// trace_dacrt with `kernels` (which must run on this CPU); options.isa is not read.
DacrtStats trace_dacrt_with(const FlatScene& scene, std::span<const Ray> rays,
                            std::span<Hit> hits, const DacrtOptions& options,
                            DacrtWorkspace& workspace, const simd::Kernels& kernels);

}  // namespace glint
