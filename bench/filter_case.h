#pragma once
// The split kernel's input for the benchmarks: 4,096 of dragon-room:4's reflection rays
// that pass the box of a node two median splits below the root, against that node's
// children's boxes: the filter the tracer runs at most nodes. filter/ times one call per
// ISA, on rays in cache, to compare the ISAs' filters alone (the leaves have leaf/).

#include <cstddef>

#include "glint/aabb.h"
#include "simd/kernels.h"

namespace glint::bench {

/// The rays and both boxes of one split; each run() filters a fresh copy of the rays.
class FilterCase {
public:
    static constexpr std::size_t kRays = 4096;

    FilterCase();  // from bench_scene("dragon-room:4"), which must outlive it
    FilterCase(const FilterCase&) = delete;
    FilterCase& operator=(const FilterCase&) = delete;

    /// Copies the rays into the working stream (untimed by the caller), so that the next
    /// run() filters the same input.
    void reset();
    /// One call of `kernel` on the working stream: the near rays stay in it, the far rays
    /// are copied out.
    simd::SplitResult run(simd::SplitKernel kernel);

private:
    Aabb near_box_, far_box_;
    float tnear_ = 0;
    simd::RayStreamStorage input_storage_, work_storage_, far_storage_;
    simd::RayStream input_, work_, far_;
};

}  // namespace glint::bench
