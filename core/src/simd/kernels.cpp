#include "kernels.h"

#include <stdexcept>

namespace glint::simd {

Kernels kernels(Isa isa) {
    switch (isa) {
        case Isa::scalar: return kernels_scalar();
        case Isa::sse4: return kernels_sse4();
        case Isa::avx2: return kernels_avx2();
        case Isa::avx512: return kernels_avx512();
        case Isa::automatic: break;
    }
    throw std::invalid_argument("simd::kernels: resolve the ISA first");
}

}  // namespace glint::simd
