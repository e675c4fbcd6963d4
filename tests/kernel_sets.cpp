#include "kernel_sets.h"

#include "glint/isa.h"

namespace glint::testing {

std::vector<KernelSet> kernel_sets() {
    std::vector<KernelSet> sets;
    for (Isa isa : {Isa::scalar, Isa::sse4, Isa::avx2, Isa::avx512}) {
        if (isa_supported(isa)) sets.push_back({std::string(to_string(isa)), simd::kernels(isa)});
    }
    if (isa_supported(Isa::avx2)) sets.push_back({"avx2 x2", sixteen_lanes_on_avx2()});
    return sets;
}

}  // namespace glint::testing
