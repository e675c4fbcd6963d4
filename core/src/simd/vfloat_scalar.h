#pragma once
// One lane, for the scalar path: the same interface as the SIMD wrappers.

#include <bit>
#include <cstddef>
#include <cstdint>

namespace glint::simd {

struct VFloat1 {
    static constexpr int kWidth = 1;
    using Mask = bool;
    float v;

    static VFloat1 load(const float* p) { return {*p}; }
    static VFloat1 broadcast(float f) { return {f}; }
    /// Lane i: lanes[i][offset].
    static VFloat1 gather(const float* const* lanes, std::size_t offset) {
        return {lanes[0][offset]};
    }
    void store(float* p) const { *p = v; }
    static unsigned bits(Mask m) { return m ? 1u : 0u; }
};

// Free functions rather than friends: GCC applies #pragma GCC target to them.
inline VFloat1 operator+(VFloat1 a, VFloat1 b) { return {a.v + b.v}; }
inline VFloat1 operator-(VFloat1 a, VFloat1 b) { return {a.v - b.v}; }
inline VFloat1 operator*(VFloat1 a, VFloat1 b) { return {a.v * b.v}; }
inline VFloat1 operator/(VFloat1 a, VFloat1 b) { return {a.v / b.v}; }
inline VFloat1 operator-(VFloat1 a) { return {-a.v}; }
/// a with its sign bit flipped where `sign` has its sign bit set.
inline VFloat1 flip_sign(VFloat1 a, VFloat1 sign) {
    return {std::bit_cast<float>(std::bit_cast<std::uint32_t>(a.v) ^
                                 (std::bit_cast<std::uint32_t>(sign.v) & 0x80000000u))};
}
inline VFloat1::Mask operator>(VFloat1 a, VFloat1 b) { return a.v > b.v; }
inline VFloat1::Mask operator>=(VFloat1 a, VFloat1 b) { return a.v >= b.v; }
inline VFloat1::Mask operator<=(VFloat1 a, VFloat1 b) { return a.v <= b.v; }
inline VFloat1::Mask operator<(VFloat1 a, VFloat1 b) { return a.v < b.v; }

inline VFloat1::Mask operator==(VFloat1 a, VFloat1 b) { return a.v == b.v; }
inline bool mask_or(bool a, bool b) { return a || b; }
/// a where m is set, else b.
inline VFloat1 select(bool m, VFloat1 a, VFloat1 b) { return m ? a : b; }
/// Lanes holding the bits of uint32 ids: a < b as unsigned integers.
inline bool id_less(VFloat1 a, VFloat1 b) {
    return std::bit_cast<std::uint32_t>(a.v) < std::bit_cast<std::uint32_t>(b.v);
}

// min and max with the operand order of the scalar ternaries they replace (x86's minps and
// maxps rules): a < b ? a : b and a > b ? a : b, so NaN lanes pick b.
inline VFloat1 min(VFloat1 a, VFloat1 b) { return {a.v < b.v ? a.v : b.v}; }
inline VFloat1 max(VFloat1 a, VFloat1 b) { return {a.v > b.v ? a.v : b.v}; }
inline VFloat1 abs(VFloat1 a) {
    return {std::bit_cast<float>(std::bit_cast<std::uint32_t>(a.v) & 0x7FFFFFFFu)};
}
/// The lanes set in `lanes`, packed to the front (one lane: nothing to pack).
inline VFloat1 compress(unsigned, VFloat1 a) { return a; }

inline bool mask_and(bool a, bool b) { return a && b; }

}  // namespace glint::simd
