#include "filter_case.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <tuple>
#include <utility>
#include <vector>

#include "bench_scenes.h"
#include "glint/ray.h"
#include "glint/ray_box.h"
#include "triangle_bins.h"

namespace glint::bench {
namespace {

/// The world box of triangles [first, last), as the tracer's nodes have it.
Aabb world_box(const FlatScene& flat, const Triangle* first, const Triangle* last) {
    return flat.grid.world_box(bounds_of({first, last}).box);
}

/// The children's boxes of the tracer's median split of triangles [first, last): the median
/// centroid on the longest axis of their centroids' box.
std::pair<Aabb, Aabb> split_boxes(const FlatScene& flat, Triangle* first, Triangle* last) {
    const int axis = bounds_of({first, last}).centroids.longest_axis();
    Triangle* const mid = first + (last - first) / 2;
    std::nth_element(first, mid, last, [axis](const Triangle& a, const Triangle& b) {
        return a.centroid2(axis) < b.centroid2(axis);
    });
    return {world_box(flat, first, mid), world_box(flat, mid, last)};
}

}  // namespace

FilterCase::FilterCase() {
    const BenchScene& s = bench_scene("dragon-room:4");
    // A node two levels down, the first quarter of the triangles by two median splits, and
    // rays that pass its box, as the tracer's filters see at such a node: some of them pass
    // both children's boxes, some one, some neither.
    std::vector<Triangle> triangles = s.flat.triangles;
    Triangle* const first = triangles.data();
    const std::size_t n = triangles.size();
    split_boxes(s.flat, first, first + n);
    split_boxes(s.flat, first, first + n / 2);
    const Aabb node_box = world_box(s.flat, first, first + n / 4);
    std::tie(near_box_, far_box_) = split_boxes(s.flat, first, first + n / 4);

    std::vector<const Ray*> in_node;
    for (const Ray& r : s.reflect) {
        if (ray_is_traceable(r) &&
            ray_overlaps_box(make_ray_slab(r), node_box, box_margin(node_box), r.tfar)) {
            in_node.push_back(&r);
        }
    }
    if (in_node.empty()) throw std::runtime_error("filter/: no ray passes the node's box");
    // Every k-th of them, in order (the tracer's streams keep the camera's order), so that
    // the sample spans the node (repeating rays if fewer than kRays pass).
    const std::size_t step = std::max<std::size_t>(1, in_node.size() / kRays);
    input_ = input_storage_.view(kRays);
    tnear_ = kInfinity;
    for (std::size_t i = 0; i < kRays; ++i) {
        const Ray& r = *in_node[(i * step) % in_node.size()];
        simd::store_ray(input_, i, r, static_cast<std::uint32_t>(i));
        tnear_ = std::min(tnear_, r.tnear);
    }
    work_ = work_storage_.view(kRays);
    far_ = far_storage_.view(kRays);
    reset();
}

void FilterCase::reset() {
    for (int f = 0; f < simd::kRayFields; ++f) {
        std::memcpy(work_.fields[f], input_.fields[f], kRays * sizeof(float));
    }
}

simd::SplitResult FilterCase::run(simd::SplitKernel kernel) {
    return kernel(work_, tnear_, near_box_, box_margin(near_box_), far_box_,
                  box_margin(far_box_), far_);
}

}  // namespace glint::bench
