#pragma once
// The widest vector any kernel uses (AVX-512: 16 floats).

#include <cstddef>

namespace glint::simd {

inline constexpr std::size_t kMaxLanes = 16;

}  // namespace glint::simd
