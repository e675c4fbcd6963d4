#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <vector>

#include "glint/dacrt.h"
#include "glint/moller_trumbore.h"
#include "glint/ray_box.h"

namespace glint {

namespace {

struct Recursion {
    const FlatScene& scene;
    const DacrtOptions& options;
    std::span<const RaySlab> slabs;       // by ray index
    std::span<const Ray> rays;            // by ray index
    std::span<Hit> best;                  // by ray index; best[i].t is the current tfar
    std::vector<Triangle>& triangles;     // partitioned in place
    DacrtStats stats;

    void leaf(std::size_t tri_begin, std::size_t tri_end, std::span<std::uint32_t> ray_ids) {
        ++stats.leaves;
        stats.pair_tests += ray_ids.size() * (tri_end - tri_begin);
        for (std::uint32_t r : ray_ids) {
            const Ray& ray = rays[r];
            for (std::size_t i = tri_begin; i < tri_end; ++i) {
                const std::uint32_t record = triangles[i].id;
                intersect_moller_trumbore(ray.origin, ray.direction, ray.tnear,
                                          scene.intersect[record], scene.prims[record],
                                          best[r]);
            }
        }
    }

    // Moves the rays that overlap `box` (before their current closest hit) to the front of
    // ray_ids and returns how many there are.
    std::size_t filter(std::span<std::uint32_t> ray_ids, const Aabb& box) {
        const float margin = box_margin(box);
        const auto middle = std::partition(ray_ids.begin(), ray_ids.end(), [&](std::uint32_t r) {
            return ray_overlaps_box(slabs[r], box, margin, best[r].t);
        });
        return static_cast<std::size_t>(middle - ray_ids.begin());
    }

    void recurse(std::size_t tri_begin, std::size_t tri_end, std::span<std::uint32_t> ray_ids,
                 std::size_t depth) {
        stats.max_depth = std::max(stats.max_depth, depth);
        const std::size_t tri_count = tri_end - tri_begin;
        if (ray_ids.empty() || tri_count == 0) return;
        if (ray_ids.size() <= options.leaf_max_rays || tri_count <= options.leaf_max_triangles) {
            leaf(tri_begin, tri_end, ray_ids);
            return;
        }

        // Split: median centroid on the longest axis of the centroid bounds. The triangle
        // count halves at every level, so the depth is at most log2(triangles).
        Aabb centroid_bounds;
        for (std::size_t i = tri_begin; i < tri_end; ++i) {
            const Aabb b = triangles[i].grid_box();
            centroid_bounds.extend(b.lo + b.hi);
        }
        const int axis = centroid_bounds.longest_axis();
        const std::size_t tri_mid = tri_begin + tri_count / 2;
        std::nth_element(triangles.begin() + static_cast<std::ptrdiff_t>(tri_begin),
                         triangles.begin() + static_cast<std::ptrdiff_t>(tri_mid),
                         triangles.begin() + static_cast<std::ptrdiff_t>(tri_end),
                         [axis](const Triangle& a, const Triangle& b) {
                             return a.centroid2(axis) < b.centroid2(axis);
                         });
        Aabb left_steps, right_steps;
        for (std::size_t i = tri_begin; i < tri_mid; ++i) {
            left_steps.extend(triangles[i].grid_box());
        }
        for (std::size_t i = tri_mid; i < tri_end; ++i) {
            right_steps.extend(triangles[i].grid_box());
        }
        const Aabb left_box = scene.grid.world_box(left_steps);
        const Aabb right_box = scene.grid.world_box(right_steps);

        // Near child first, by the majority of the rays' directions along the split axis.
        std::size_t positive = 0;
        for (std::uint32_t r : ray_ids) positive += rays[r].direction[axis] >= 0 ? 1 : 0;
        const bool left_first = 2 * positive >= ray_ids.size();

        struct Child {
            std::size_t begin, end;
            const Aabb* box;
        };
        const Child left{tri_begin, tri_mid, &left_box}, right{tri_mid, tri_end, &right_box};
        stats.box_tests += 2 * ray_ids.size();
        for (const Child& child : left_first ? std::array{left, right} : std::array{right, left}) {
            const std::size_t kept = filter(ray_ids, *child.box);
            recurse(child.begin, child.end, ray_ids.first(kept), depth + 1);
        }
    }
};

}  // namespace

DacrtStats trace_dacrt_reference(const FlatScene& scene, std::span<const Ray> rays,
                                 std::span<Hit> hits, const DacrtOptions& options) {
    if (hits.size() != rays.size()) throw std::invalid_argument("trace_dacrt: size mismatch");
    if (rays.size() >= kMissPrim) throw std::invalid_argument("trace_dacrt: too many rays");
    if (!scene.tables_agree()) {
        throw std::invalid_argument("trace_dacrt: the scene's record tables differ in size");
    }

    std::vector<RaySlab> slabs(rays.size());
    std::vector<std::uint32_t> ray_ids;
    ray_ids.reserve(rays.size());
    for (std::size_t i = 0; i < rays.size(); ++i) {
        hits[i] = Hit{};
        if (!ray_is_traceable(rays[i])) continue;  // misses, and never enters the recursion
        hits[i].t = rays[i].tfar;
        slabs[i] = make_ray_slab(rays[i]);
        ray_ids.push_back(static_cast<std::uint32_t>(i));
    }
    std::vector<Triangle> triangles = scene.triangles;

    Recursion recursion{scene, options, slabs, rays, hits, triangles, {}};
    recursion.recurse(0, triangles.size(), ray_ids, 0);

    for (Hit& h : hits) {
        if (!h.is_hit()) h = Hit{};  // a miss reports t = +inf, u = v = 0
    }
    return recursion.stats;
}

}  // namespace glint
