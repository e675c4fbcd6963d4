#pragma once
// SplitMix64 (Steele, Lea and Flood 2014): a counter-based generator, so a value depends only
// on its seed and index, never on which thread asked first.

#include <cstdint>

namespace glint {

/// Advances `state` and returns the next 64 random bits.
inline std::uint64_t splitmix64(std::uint64_t& state) {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

}  // namespace glint
