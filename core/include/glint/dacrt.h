#pragma once
// Divide-and-conquer ray tracing as the thesis describes it (after Mora 2011, "Naive ray
// tracing: a divide-and-conquer approach"): no acceleration structure is kept. At each step
// the triangles are split at the median centroid on the longest axis of their centroid
// bounds (std::nth_element), the rays are filtered against each half's box, and both halves
// recurse; when few rays or few triangles remain, every pair is tested.
//
// This is the serial reference. It partitions an index list of rays in place (each child
// re-filters the parent's list), visits the nearer child first by the rays' majority
// direction, and skips a child for a ray whose closest hit is already nearer than the box.

#include <cstddef>
#include <span>

#include "glint/flat_scene.h"
#include "glint/ray.h"

namespace glint {

/// Thresholds of the recursion.
struct DacrtOptions {
    /// Stop splitting when at most this many rays remain: test all pairs.
    std::size_t leaf_max_rays = 8;
    /// Stop splitting when at most this many triangles remain: test all pairs.
    std::size_t leaf_max_triangles = 8;
};

/// Per-call counters, for benchmarks and tests of the recursion itself.
struct DacrtStats {
    std::size_t leaves = 0;
    std::size_t pair_tests = 0;
    std::size_t max_depth = 0;
};

/// Traces every ray; hits.size() must equal rays.size(). Answers are exactly the oracle's.
DacrtStats trace_dacrt_reference(const FlatScene& scene, std::span<const Ray> rays,
                                 std::span<Hit> hits, const DacrtOptions& options = {});

}  // namespace glint
