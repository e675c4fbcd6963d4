#pragma once
// The leaf kernel's input for the benchmarks: by default 4,096 rays against 64 of
// dragon-room:4's triangles, with the rays aimed at the triangles so that the hit path runs
// too. leaf/ times one call per ISA; machine-speedup/leaf runs many at once, to see what a
// second thread adds to the leaves when nothing else is shared. leaf-few-rays/ times a leaf
// by cost (few rays, many triangles) in both orientations of the kernel.

#include <cstddef>
#include <span>
#include <vector>

#include "glint/triangle.h"
#include "simd/kernels.h"

namespace glint::bench {

/// The rays and triangles of one leaf; read-only once built, so threads may share it.
class LeafCase {
public:
    /// From bench_scene("dragon-room:4"), which must outlive it; at most 6,000 triangles.
    explicit LeafCase(std::size_t rays = 4096, std::size_t triangles = 64);
    LeafCase(const LeafCase&) = delete;
    LeafCase& operator=(const LeafCase&) = delete;

    /// One call of `kernel` over every pair, into `best` (one per thread, reset here).
    void run(simd::LeafKernel kernel, std::vector<float>& best_t,
             std::vector<float>& best_prim) const;

    std::size_t pairs() const { return stream_.size * triangles_.size(); }

private:
    std::span<const Triangle> triangles_;
    const IntersectTriangle* intersect_;
    const std::uint32_t* prims_;
    simd::RayStreamStorage storage_;
    simd::RayStream stream_;
};

}  // namespace glint::bench
