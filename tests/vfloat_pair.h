#pragma once
// Two vectors of a wrapper H (VFloat8 of AVX2, say) as one vector of twice its lanes, with
// the interface of the wrappers in core/src/simd: lane i is lane i of the low half below
// H::kWidth, lane i - H::kWidth of the high half above. Each operation is H's on each half,
// so a lane computes exactly what it computes in H. It lets the tests run the kernels at
// AVX-512's 16 lanes on a CPU without AVX-512: their tails, masks and side words at that
// width, which VFloat16 alone would leave untested there (tests/kernel_sets.h). Include it
// after H's wrapper, inside H's target region.

#include <algorithm>
#include <bit>
#include <cstddef>

namespace glint::simd {

/// A mask of a VFloatPair: one of H's per half.
template <typename HalfMask>
struct MaskPair {
    HalfMask lo, hi;
};

template <typename H>
struct VFloatPair {
    static constexpr int kWidth = 2 * H::kWidth;
    using Mask = MaskPair<typename H::Mask>;
    H lo, hi;

    static VFloatPair load(const float* p) { return {H::load(p), H::load(p + H::kWidth)}; }
    static VFloatPair broadcast(float f) { return {H::broadcast(f), H::broadcast(f)}; }
    static VFloatPair gather(const float* const* lanes, std::size_t offset) {
        return {H::gather(lanes, offset), H::gather(lanes + H::kWidth, offset)};
    }
    void store(float* p) const {
        lo.store(p);
        hi.store(p + H::kWidth);
    }
    static unsigned bits(Mask m) { return H::bits(m.lo) | H::bits(m.hi) << H::kWidth; }
};

template <typename H>
VFloatPair<H> operator+(VFloatPair<H> a, VFloatPair<H> b) { return {a.lo + b.lo, a.hi + b.hi}; }
template <typename H>
VFloatPair<H> operator-(VFloatPair<H> a, VFloatPair<H> b) { return {a.lo - b.lo, a.hi - b.hi}; }
template <typename H>
VFloatPair<H> operator*(VFloatPair<H> a, VFloatPair<H> b) { return {a.lo * b.lo, a.hi * b.hi}; }
template <typename H>
VFloatPair<H> operator/(VFloatPair<H> a, VFloatPair<H> b) { return {a.lo / b.lo, a.hi / b.hi}; }
template <typename H>
VFloatPair<H> operator-(VFloatPair<H> a) { return {-a.lo, -a.hi}; }
template <typename H>
VFloatPair<H> flip_sign(VFloatPair<H> a, VFloatPair<H> sign) {
    return {flip_sign(a.lo, sign.lo), flip_sign(a.hi, sign.hi)};
}

template <typename H>
auto operator>(VFloatPair<H> a, VFloatPair<H> b) { return MaskPair{a.lo > b.lo, a.hi > b.hi}; }
template <typename H>
auto operator>=(VFloatPair<H> a, VFloatPair<H> b) { return MaskPair{a.lo >= b.lo, a.hi >= b.hi}; }
template <typename H>
auto operator<=(VFloatPair<H> a, VFloatPair<H> b) { return MaskPair{a.lo <= b.lo, a.hi <= b.hi}; }
template <typename H>
auto operator<(VFloatPair<H> a, VFloatPair<H> b) { return MaskPair{a.lo < b.lo, a.hi < b.hi}; }
template <typename H>
auto operator==(VFloatPair<H> a, VFloatPair<H> b) { return MaskPair{a.lo == b.lo, a.hi == b.hi}; }
template <typename HalfMask>
MaskPair<HalfMask> mask_or(MaskPair<HalfMask> a, MaskPair<HalfMask> b) {
    return {mask_or(a.lo, b.lo), mask_or(a.hi, b.hi)};
}
template <typename HalfMask>
MaskPair<HalfMask> mask_and(MaskPair<HalfMask> a, MaskPair<HalfMask> b) {
    return {mask_and(a.lo, b.lo), mask_and(a.hi, b.hi)};
}
template <typename H>
VFloatPair<H> select(typename VFloatPair<H>::Mask m, VFloatPair<H> a, VFloatPair<H> b) {
    return {select(m.lo, a.lo, b.lo), select(m.hi, a.hi, b.hi)};
}
template <typename H>
auto id_less(VFloatPair<H> a, VFloatPair<H> b) {
    return MaskPair{id_less(a.lo, b.lo), id_less(a.hi, b.hi)};
}

template <typename H>
VFloatPair<H> min(VFloatPair<H> a, VFloatPair<H> b) { return {min(a.lo, b.lo), min(a.hi, b.hi)}; }
template <typename H>
VFloatPair<H> max(VFloatPair<H> a, VFloatPair<H> b) { return {max(a.lo, b.lo), max(a.hi, b.hi)}; }
template <typename H>
VFloatPair<H> abs(VFloatPair<H> a) { return {abs(a.lo), abs(a.hi)}; }

/// The lanes set in `lanes`, packed to the front: the low half's, then the high half's (the
/// other lanes: zero).
template <typename H>
VFloatPair<H> compress(unsigned lanes, VFloatPair<H> a) {
    constexpr int W = H::kWidth;
    const unsigned low_lanes = lanes & ((1u << W) - 1), high_lanes = lanes >> W;
    const int low = std::popcount(low_lanes), high = std::popcount(high_lanes);
    float packed[2 * W], high_packed[W];
    compress(low_lanes, a.lo).store(packed);
    compress(high_lanes, a.hi).store(high_packed);
    std::copy_n(high_packed, high, packed + low);
    std::fill(packed + low + high, packed + 2 * W, 0.0f);
    return VFloatPair<H>::load(packed);
}

}  // namespace glint::simd
