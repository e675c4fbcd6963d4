#pragma once
// The SIMD instruction sets the tracer's filters and leaves can use, chosen once at run time.

#include <optional>
#include <string>
#include <string_view>

namespace glint {

enum class Isa {
    automatic,  ///< the widest this CPU supports
    scalar,     ///< one lane
    sse4,       ///< 4 lanes, SSE4.1
    avx2,       ///< 8 lanes, AVX2 (no FMA: every path rounds the same way)
    avx512,     ///< 16 lanes, AVX-512F
};

std::string_view to_string(Isa isa);
std::optional<Isa> parse_isa(std::string_view name);

/// Can this CPU run it? (automatic and scalar: always.)
bool isa_supported(Isa isa);

/// automatic resolved to the widest supported ISA; others unchanged.
Isa resolve_isa(Isa isa);

}  // namespace glint
