// Every kernel set's kernels (kernel_sets.h: every ISA the CPU has, and 16 lanes on pairs of
// AVX2 vectors) against the scalar statements they implement, bit for bit:
//  - the leaf, with the rays in the lanes and with the triangles in the lanes, against
//    moller_trumbore_candidate (the test without its hit point check, which the trace
//    makes on each ray's final winner) over every pair, for every number of rays
//    and triangles up to 40 (so every tail length of every width), with zero-area and
//    duplicated triangles, NaN rays and rays that start with an earlier hit; both with
//    every ray's own tnear read by its id, and with one tnear for all; and on a grid of
//    exact edge cases (zero det, u, v, t and u + v - det, of either sign);
//  - the filters (the partition, and the split into both children at once) against
//    ray_overlaps_box from the floor of the rays' starts: the rays kept, their order, the
//    counts of positive directions, every field moved with its ray, nothing written past
//    the stream.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <numeric>
#include <random>
#include <string>
#include <utility>

#include "glint/moller_trumbore.h"
#include "glint/ray_box.h"
#include "kernel_sets.h"
#include "simd/kernels.h"
#include "test_support.h"

namespace glint {
namespace {

simd::RayStream stream_of(std::span<const Ray> rays, simd::RayStreamStorage& storage) {
    const simd::RayStream s = storage.view(rays.size());
    for (std::size_t i = 0; i < rays.size(); ++i) simd::store_ray(s, i, rays[i], static_cast<std::uint32_t>(i));
    return s;
}

// The stream of `rays` in reverse order, each under its own id: a leaf that read a ray's
// tnear by its place in the stream rather than by its id would be caught.
simd::RayStream reversed_stream_of(std::span<const Ray> rays, simd::RayStreamStorage& storage) {
    const simd::RayStream s = storage.view(rays.size());
    for (std::size_t i = 0; i < rays.size(); ++i) {
        const std::size_t r = rays.size() - 1 - i;
        simd::store_ray(s, i, rays[r], static_cast<std::uint32_t>(r));
    }
    return s;
}

// The starts of `rays` as the tracer finds them: from the least and greatest tnear of the
// traceable ones.
simd::RayStarts starts_of(std::span<const Ray> rays) {
    float least = kInfinity, greatest = -kInfinity;
    for (const Ray& r : rays) {
        if (!ray_is_traceable(r)) continue;
        least = std::min(least, r.tnear);
        greatest = std::max(greatest, r.tnear);
    }
    return simd::RayStarts::of(rays, least, greatest);
}

// One leaf of `rays` against every triangle of `flat`, from the kernel and from the scalar
// test. Every fifth traceable ray starts with an earlier hit (from `rng`).
void expect_leaf_matches_scalar_test(simd::LeafKernel kernel, const FlatScene& flat,
                                     std::span<const Ray> rays, std::mt19937& rng,
                                     const std::string& where) {
    const std::size_t count = flat.triangles.size(), ray_count = rays.size();
    const simd::RayStarts starts = starts_of(rays);
    simd::RayStreamStorage storage;
    const simd::RayStream stream = reversed_stream_of(rays, storage);
    // In stream order, as the kernel sees them: ray r is at ray_count - 1 - r.
    std::vector<float> best_t(ray_count + simd::kMaxLanes), best_prim(best_t.size());
    std::vector<Hit> expected(ray_count);
    for (std::size_t r = 0; r < ray_count; ++r) {
        const std::size_t at = ray_count - 1 - r;
        // Each ray starts from its record's tfar, as in the tracer: -inf for an untraceable
        // one (a root that is a leaf gets them), which must miss.
        const bool traceable = ray_is_traceable(rays[r]);
        expected[r] = Hit{kMissPrim, stream.fields[simd::tfar][at]};
        if (traceable && r % 5 == 1) {  // an earlier hit that some triangles beat
            expected[r] = Hit{static_cast<std::uint32_t>(rng() % count), 1.5f, 0, 0};
        }
        best_t[at] = expected[r].t;
        best_prim[at] = std::bit_cast<float>(expected[r].prim);
        if (!traceable) continue;
        for (std::uint32_t id = 0; id < count; ++id) {
            moller_trumbore_candidate(rays[r].origin, rays[r].direction, rays[r].tnear,
                                      flat.intersect[flat.records[id]], id, expected[r]);
        }
    }
    kernel(stream, starts, flat.triangles, flat.intersect.data(), flat.prims.data(),
           {best_t.data(), best_prim.data()});
    for (std::size_t r = 0; r < ray_count; ++r) {
        const std::size_t at = ray_count - 1 - r;
        ASSERT_EQ(std::bit_cast<std::uint32_t>(best_t[at]),
                  std::bit_cast<std::uint32_t>(expected[r].t))
            << where << ", ray " << r << " of " << ray_count;
        ASSERT_EQ(std::bit_cast<std::uint32_t>(best_prim[at]), expected[r].prim)
            << where << ", ray " << r << " of " << ray_count;
    }
}

// The same for `ray_count` of mixed_rays, the first with a NaN origin. `one_start`: every
// ray starts at one tnear, which the kernel broadcasts; else each has its own, which the
// kernel reads by id.
void expect_leaf_matches_scalar_test(simd::LeafKernel kernel, const FlatScene& flat,
                                     std::size_t ray_count, bool one_start, std::mt19937& rng,
                                     const std::string& where) {
    auto rays = testing::mixed_rays(flat, ray_count, 1000 * flat.triangles.size() + ray_count);
    rays[0].origin.x = std::nanf("");
    if (one_start) {
        for (Ray& r : rays) r.tnear = 0.25f;
        ASSERT_EQ(starts_of(rays).by_id, nullptr) << where;
    }
    expect_leaf_matches_scalar_test(kernel, flat, rays, rng, where);
}

// Both orientations of a set's leaf kernel, with the name a failure reports.
std::array<std::pair<std::string, simd::LeafKernel>, 2> leaf_kernels(
    const testing::KernelSet& set) {
    return {{{set.name + ", rays in the lanes", set.kernels.leaf},
             {set.name + ", triangles in the lanes", set.kernels.leaf_triangle_lanes}}};
}

TEST(LeafKernel, EveryIsaMatchesTheScalarTest) {
    std::mt19937 rng(77);
    // Up to 40 triangles, and across the leaf's batches of simd::kLeafBatch.
    std::vector<std::size_t> counts;
    for (std::size_t count = 1; count <= 40; count += (count < 20 ? 1 : 7)) {
        counts.push_back(count);
    }
    for (std::size_t count : {simd::kLeafBatch - 1, simd::kLeafBatch, simd::kLeafBatch + 1,
                               3 * simd::kLeafBatch + 5}) {
        counts.push_back(count);
    }
    const std::vector<testing::KernelSet> sets = testing::kernel_sets();
    for (const testing::KernelSet& set : sets) {
        for (std::size_t count : counts) {
            // Records in a random order: the kernels must take each triangle's id from
            // prims, not from where its record lies.
            FlatScene flat = testing::with_records_shuffled(
                testing::make_soup(testing::SoupKind::zero_area, count, count), count);
            // An exact duplicate: the tie rule, by id.
            if (count > 2) flat.intersect[flat.records[1]] = flat.intersect[flat.records[0]];
            for (std::size_t ray_count = 1; ray_count <= 40; ++ray_count) {
                for (const bool one_start : {false, true}) {
                    for (const auto& [name, kernel] : leaf_kernels(set)) {
                        const std::string where = name + ", " + std::to_string(count) +
                                                  " triangles" +
                                                  (one_start ? ", one start" : ", own starts");
                        expect_leaf_matches_scalar_test(kernel, flat, ray_count, one_start, rng,
                                                        where);
                        if (::testing::Test::HasFatalFailure()) return;
                    }
                }
            }
        }
    }
    EXPECT_GE(sets.size(), 2u);
}

// Random rays seldom give the test's exact edge cases: det, u, v, u + v - det or t exactly
// zero, with either sign. Small integer triangles and rays on a grid give them all: rays in
// a triangle's plane, through its vertices and along its edges, from points on its plane,
// in both orientations of each triangle.
TEST(LeafKernel, EveryIsaMatchesTheScalarTestOnExactEdgeCases) {
    std::vector<std::array<Vec3, 3>> triangles;
    for (const Vec3 offset : {Vec3{0, 0, 0}, Vec3{1, -1, 0}}) {
        const Vec3 a = offset, b = offset + Vec3{2, 0, 0}, c = offset + Vec3{0, 2, 0};
        triangles.push_back({a, b, c});
        triangles.push_back({a, c, b});  // the other winding: det of the other sign
        triangles.push_back({a, b, offset + Vec3{0, 0, 2}});
        triangles.push_back({a, a, b});  // zero area
    }
    const FlatScene flat = testing::make_flat(triangles);
    std::vector<Ray> rays;
    for (float ox : {-0.0f, 0.0f, 1.0f}) {
        for (float oy : {0.0f, 1.0f}) {
            for (float oz : {-1.0f, -0.0f, 0.0f, 1.0f}) {
                for (float dx : {-1.0f, 0.0f, 1.0f}) {
                    for (float dy : {-1.0f, -0.0f, 1.0f}) {
                        for (float dz : {-1.0f, 0.0f, 1.0f}) {
                            Ray r;
                            r.origin = {ox, oy, oz};
                            r.direction = {dx, dy, dz};
                            r.tnear = 0;
                            r.tfar = kInfinity;
                            rays.push_back(r);
                        }
                    }
                }
            }
        }
    }
    std::mt19937 rng(79);
    const std::vector<testing::KernelSet> sets = testing::kernel_sets();
    for (const testing::KernelSet& set : sets) {
        for (const auto& [name, kernel] : leaf_kernels(set)) {
            expect_leaf_matches_scalar_test(kernel, flat, rays, rng, name);
            if (::testing::Test::HasFatalFailure()) return;
        }
    }
    EXPECT_GE(sets.size(), 2u);
}

// Random boxes, some around the rays' origins and some flat or far away.
Aabb random_box(std::mt19937& rng) {
    std::uniform_real_distribution<float> coord(-2.5f, 2.5f), size(0.0f, 1.5f);
    const Vec3 lo{coord(rng), coord(rng), coord(rng)};
    Vec3 extent{size(rng), size(rng), size(rng)};
    if (rng() % 4 == 0) extent.y = 0;  // a flat box: a wall
    return {lo, lo + extent};
}

// The reference filter: the scalar slab test on each record, in order.
struct Kept {
    std::vector<std::uint32_t> ids, dropped;
    simd::BelowCentre below_centre = {};  // of the kept rays, below the box's centre
};

Kept kept_by_slab_test(const simd::RayStream& s, float tnear, const Aabb& box) {
    Kept kept;
    const Vec3 centre = simd::ordering_centre(box);
    for (std::size_t i = 0; i < s.size; ++i) {
        const Vec3 origin = s.origin(i);
        const Vec3 inv{safe_inverse(s.fields[simd::dx][i]), safe_inverse(s.fields[simd::dy][i]),
                       safe_inverse(s.fields[simd::dz][i])};
        const bool keep = ray_overlaps_box(origin, inv, ray_margin(origin), tnear,
                                           s.fields[simd::tfar][i], box, box_margin(box));
        (keep ? kept.ids : kept.dropped).push_back(s.ray_id(i));
        for (int axis = 0; axis < 3; ++axis) {
            if (keep && origin[axis] < centre[axis]) ++kept.below_centre[axis];
        }
    }
    return kept;
}

// `stream` holds the kept rays first, in order, with all their fields, then (if
// `keeps_dropped`) the others in order; the records of `all` past the stream's end are
// untouched.
void expect_partitioned(const simd::RayStream& stream, const simd::RayStream& all,
                        const simd::RayStream& original, const Kept& kept,
                        const simd::FilterResult& result, bool keeps_dropped,
                        const std::string& where) {
    ASSERT_EQ(result.count, kept.ids.size()) << where;
    EXPECT_EQ(result.below_centre, kept.below_centre) << where;
    for (std::size_t j = 0; j < (keeps_dropped ? stream.size : kept.ids.size()); ++j) {
        const std::uint32_t id = j < kept.ids.size() ? kept.ids[j] : kept.dropped[j - kept.ids.size()];
        for (int f = 0; f < simd::kRayFields; ++f) {
            ASSERT_EQ(std::bit_cast<std::uint32_t>(stream.fields[f][j]),
                      std::bit_cast<std::uint32_t>(original.fields[f][id]))
                << where << ", field " << f << " of record " << j;
        }
    }
    for (std::size_t j = stream.size; j < all.size; ++j) {
        for (int f = 0; f < simd::kRayFields; ++f) {
            ASSERT_EQ(std::bit_cast<std::uint32_t>(all.fields[f][j]),
                      std::bit_cast<std::uint32_t>(original.fields[f][j]))
                << where << ": record " << j << " past the end was written";
        }
    }
}

// The two passes of a split in chunks (of 48 rays, placed last chunk first) give the
// one-pass split's near and far streams, `near` and `far`, bit for bit, and its counts.
void expect_split_in_chunks_alike(const simd::Kernels& k, std::span<const Ray> rays,
                                  std::size_t n, float floor, const Aabb& near_box,
                                  const Aabb& far_box, const simd::RayStream& near,
                                  const simd::RayStream& far, const simd::SplitResult& split,
                                  const std::string& where) {
    constexpr std::size_t kChunk = 48;
    const std::size_t chunks = (n + kChunk - 1) / kChunk;
    const std::size_t words = kChunk / k.lanes;
    simd::RayStreamStorage storage, near_storage, far_storage;
    const simd::RayStream stream = stream_of(rays, storage).first(n);
    const simd::RayStream near_out = near_storage.view(n), far_out = far_storage.view(n);
    std::vector<std::uint32_t> sides(chunks * words);
    std::vector<simd::SplitResult> found(chunks);
    for (std::size_t c = 0; c < chunks; ++c) {
        found[c] = k.split_sides(stream, c * kChunk, std::min(n, (c + 1) * kChunk), floor,
                                 near_box, box_margin(near_box), far_box, box_margin(far_box),
                                 sides.data() + c * words);
    }
    std::vector<simd::SplitPlace> places(chunks);
    const simd::SplitResult total = simd::place_chunks(found, near_out, far_out, places);
    for (std::size_t c = chunks; c-- > 0;) {
        k.split_place(stream, c * kChunk, std::min(n, (c + 1) * kChunk), sides.data() + c * words,
                      places[c]);
    }
    ASSERT_EQ(total.near.count, split.near.count) << where << ", chunks";
    ASSERT_EQ(total.far.count, split.far.count) << where << ", chunks";
    EXPECT_EQ(total.near.below_centre, split.near.below_centre) << where << ", chunks";
    EXPECT_EQ(total.far.below_centre, split.far.below_centre) << where << ", chunks";
    for (int side = 0; side < 2; ++side) {
        const simd::RayStream& expected = side ? far : near;
        const simd::RayStream& got = side ? far_out : near_out;
        for (std::size_t j = 0; j < (side ? split.far.count : split.near.count); ++j) {
            for (int f = 0; f < simd::kRayFields; ++f) {
                ASSERT_EQ(std::bit_cast<std::uint32_t>(got.fields[f][j]),
                          std::bit_cast<std::uint32_t>(expected.fields[f][j]))
                    << where << ", chunks, " << (side ? "far" : "near") << " record " << j;
            }
        }
    }
    // A side given no output is not placed, and the other is placed as before.
    simd::RayStreamStorage far_only_storage;
    const simd::RayStream far_only = far_only_storage.view(n);
    simd::place_chunks(found, simd::RayStream{}, far_only, places);
    for (std::size_t c = 0; c < chunks; ++c) {
        k.split_place(stream, c * kChunk, std::min(n, (c + 1) * kChunk), sides.data() + c * words,
                      places[c]);
    }
    for (std::size_t j = 0; j < split.far.count; ++j) {
        for (int f = 0; f < simd::kRayFields; ++f) {
            ASSERT_EQ(std::bit_cast<std::uint32_t>(far_only.fields[f][j]),
                      std::bit_cast<std::uint32_t>(far.fields[f][j]))
                << where << ", chunks, far placed alone, record " << j;
        }
    }
}

TEST(RayFilter, EveryIsaKeepsExactlyTheRaysOfTheSlabTest) {
    std::mt19937 rng(5);
    const FlatScene flat = testing::make_soup(testing::SoupKind::uniform, 50, 3);
    const std::vector<testing::KernelSet> sets = testing::kernel_sets();
    for (const testing::KernelSet& set : sets) {
        const simd::Kernels& k = set.kernels;
        // Every size to past four blocks of the widest ISA, then a few of many chunks.
        std::vector<std::size_t> sizes(71);
        std::iota(sizes.begin(), sizes.end(), std::size_t{0});
        sizes.insert(sizes.end(), {127, 128, 129, 1000, 4099});
        for (std::size_t n : sizes) {
            auto rays = testing::mixed_rays(flat, n + 8, 100 + n);  // 8 beyond the stream
            if (n > 3) rays[3].direction = {0, 0, 0};              // untraceable: never kept
            if (n > 5) rays[5].tnear = std::nanf("");
            simd::RayStreamStorage storage, split_storage, scratch, far_out;
            const Aabb box = random_box(rng), far_box = random_box(rng);
            simd::RayStreamStorage original_storage;
            const simd::RayStream original = stream_of(rays, original_storage);
            const simd::RayStream stream_for_split = stream_of(rays, split_storage).first(n);
            const simd::RayStream stream = stream_of(rays, storage).first(n);
            const simd::RayStream all = stream_of(rays, storage);  // the same arrays, to n + 8
            const std::string where = set.name + ", n " + std::to_string(n);

            // The floor of the rays' starts, or below it (a filter may start from any floor).
            const float floor = starts_of(std::span(rays).first(n)).floor - float(n % 3) * 0.5f;
            const Kept near = kept_by_slab_test(original.first(n), floor, box);
            const Kept far = kept_by_slab_test(original.first(n), floor, far_box);
            const simd::FilterResult parted =
                k.partition(stream, floor, box, box_margin(box), scratch.view(n));
            expect_partitioned(stream, all, original, near, parted, true, where + ", partition");
            const simd::SplitResult split =
                k.split(stream_for_split, floor, box, box_margin(box), far_box,
                        box_margin(far_box), far_out.view(n));
            expect_partitioned(stream_for_split, split_storage.view(n + 8), original, near,
                               split.near, false, where + ", split near");
            ASSERT_EQ(split.far.count, far.ids.size()) << where;
            EXPECT_EQ(split.far.below_centre, far.below_centre) << where;
            const simd::RayStream copied = far_out.view(n);
            for (std::size_t j = 0; j < far.ids.size(); ++j) {
                ASSERT_EQ(copied.ray_id(j), far.ids[j]) << where << ", split far";
            }
            expect_split_in_chunks_alike(k, rays, n, floor, box, far_box, stream_for_split,
                                         copied, split, where);
        }
    }
    EXPECT_GE(sets.size(), 2u);
}

TEST(SimdKernels, IsaNamesRoundTrip) {
    for (Isa isa : {Isa::automatic, Isa::scalar, Isa::sse4, Isa::avx2, Isa::avx512}) {
        EXPECT_EQ(parse_isa(to_string(isa)), isa);
    }
    EXPECT_FALSE(parse_isa("neon").has_value());
    EXPECT_NE(resolve_isa(Isa::automatic), Isa::automatic);
    EXPECT_TRUE(isa_supported(resolve_isa(Isa::automatic)));
}

}  // namespace
}  // namespace glint
