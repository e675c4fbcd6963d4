#include "glint/isa.h"

namespace glint {

std::string_view to_string(Isa isa) {
    switch (isa) {
        case Isa::automatic: return "auto";
        case Isa::scalar: return "scalar";
        case Isa::sse4: return "sse4";
        case Isa::avx2: return "avx2";
        case Isa::avx512: return "avx512";
    }
    return "?";
}

std::optional<Isa> parse_isa(std::string_view name) {
    for (Isa isa : {Isa::automatic, Isa::scalar, Isa::sse4, Isa::avx2, Isa::avx512}) {
        if (name == to_string(isa)) return isa;
    }
    return std::nullopt;
}

bool isa_supported(Isa isa) {
    __builtin_cpu_init();
    switch (isa) {
        case Isa::automatic:
        case Isa::scalar: return true;
        case Isa::sse4: return __builtin_cpu_supports("sse4.1");
        case Isa::avx2: return __builtin_cpu_supports("avx2");
        case Isa::avx512: return __builtin_cpu_supports("avx512f");
    }
    return false;
}

Isa resolve_isa(Isa isa) {
    if (isa != Isa::automatic) return isa;
    for (Isa wide : {Isa::avx512, Isa::avx2, Isa::sse4}) {
        if (isa_supported(wide)) return wide;
    }
    return Isa::scalar;
}

}  // namespace glint
