#pragma once
// A ray's closest hit so far as one 64-bit key, (t as ordered bits) << 32 | prim, which the
// parallel tracer's tasks lower to a min (dacrt_parallel.cpp). The keys' integer
// order is the tie rule of ray.h: smaller t, then smaller id.

#include <bit>
#include <cstdint>

namespace glint {

/// A float as an unsigned integer in the same order (t is never NaN here; -0 was made +0).
inline std::uint32_t ordered_bits(float t) {
    const auto b = std::bit_cast<std::uint32_t>(t);
    return (b & 0x80000000u) ? ~b : (b | 0x80000000u);
}
inline float from_ordered_bits(std::uint32_t o) {
    return std::bit_cast<float>((o & 0x80000000u) ? (o & 0x7FFFFFFFu) : ~o);
}
inline std::uint64_t hit_key(float t, std::uint32_t prim) {
    return (std::uint64_t{ordered_bits(t)} << 32) | prim;
}
inline float t_of_key(std::uint64_t key) { return from_ordered_bits(std::uint32_t(key >> 32)); }
inline std::uint32_t prim_of_key(std::uint64_t key) { return static_cast<std::uint32_t>(key); }

}  // namespace glint
