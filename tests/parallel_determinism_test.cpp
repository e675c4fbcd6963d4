// The task-parallel tracer: identical to the serial reference and the oracle, bit for bit,
// for any thread count (also oversubscribed) and any spawn cutoff, and across runs.

#include <gtest/gtest.h>

#include <tbb/task_arena.h>

#include <array>
#include <random>

#include "glint/builtin_scenes.h"
#include "glint/camera_rays.h"
#include "glint/dacrt.h"
#include "glint/oracle.h"
#include "glint/ray_file.h"
#include "dacrt_with_kernels.h"
#include "kernel_sets.h"
#include "task_sync.h"
#include "test_support.h"

namespace glint {
namespace {

using testing::SoupKind;

std::vector<Hit> trace_in_arena(int threads, const FlatScene& flat, const std::vector<Ray>& rays,
                                const DacrtOptions& options) {
    std::vector<Hit> hits(rays.size());
    tbb::task_arena arena(threads);
    arena.execute([&] { trace_dacrt(flat, rays, hits, options); });
    return hits;
}

// The same with a set of kernels (kernel_sets.h) in place of options.isa's.
std::vector<Hit> trace_in_arena(int threads, const FlatScene& flat, const std::vector<Ray>& rays,
                                const DacrtOptions& options, const simd::Kernels& kernels) {
    std::vector<Hit> hits(rays.size());
    DacrtWorkspace workspace;
    tbb::task_arena arena(threads);
    arena.execute([&] { trace_dacrt_with(flat, rays, hits, options, workspace, kernels); });
    return hits;
}

// A trace in an arena of `threads`, with its counters and how many threads it could use
// (the arena's, within the machine's: task_sync.h).
struct CountedTrace {
    std::vector<Hit> hits;
    DacrtStats stats;
    int usable = 0;
};
CountedTrace trace_counted(int threads, const FlatScene& flat, const std::vector<Ray>& rays,
                           const DacrtOptions& options) {
    CountedTrace trace{std::vector<Hit>(rays.size()), {}, 0};
    tbb::task_arena arena(threads);
    arena.execute([&] {
        trace.stats = trace_dacrt(flat, rays, trace.hits, options);
        trace.usable = task_threads();
    });
    return trace;
}

// The thesis's splits: every split that does not spawn filters its stream in place.
DacrtOptions in_place() {
    DacrtOptions o;
    o.serial_copy_factor = 0;
    return o;
}

// Spawn at every node that has two rays, split in chunks wherever the threads allow, and
// open a key window for every leaf that may have one: the most concurrency a small case
// can have.
DacrtOptions eager_spawning() {
    DacrtOptions o;
    o.parallel_min_work = 1;
    o.parallel_min_rays = 2;
    o.parallel_split_min_rays = 2;
    o.window_min_rays = 2;
    return o;
}

class ParallelSoups : public ::testing::TestWithParam<SoupKind> {};

TEST_P(ParallelSoups, EqualsOracleForEveryThreadCount) {
    const FlatScene flat = testing::make_soup(GetParam(), 2000, 17);
    const auto rays = testing::mixed_rays(flat, 6000, 23);
    std::vector<Hit> expected(rays.size());
    trace_oracle(flat, rays, expected);
    for (const testing::KernelSet& set : testing::kernel_sets()) {
        for (int threads : {1, 2, 3, 8, 17}) {
            for (const DacrtOptions& options : {DacrtOptions{}, eager_spawning(), in_place()}) {
                EXPECT_TRUE(testing::hits_identical(
                    expected, trace_in_arena(threads, flat, rays, options, set.kernels)))
                    << set.name << ", " << threads << " threads, min work "
                    << options.parallel_min_work << ", copy factor "
                    << options.serial_copy_factor;
            }
        }
    }
}

// Where a triangle's records lie changes no hit: the soups with their records in random
// orders give the hits of the oracle on the records in id order, from the oracle, the
// serial reference and the parallel tracer with every kernel set; the duplicated soup's
// exact ties are still decided by triangle id.
TEST_P(ParallelSoups, RecordOrderChangesNoHit) {
    const FlatScene flat = testing::make_soup(GetParam(), 2000, 17);
    const auto rays = testing::mixed_rays(flat, 6000, 23);
    std::vector<Hit> expected(rays.size()), hits(rays.size());
    trace_oracle(flat, rays, expected);
    for (const std::uint64_t seed : {1u, 2u}) {
        const FlatScene shuffled = testing::with_records_shuffled(flat, seed);
        ASSERT_NE(shuffled.prims, flat.prims);
        trace_oracle(shuffled, rays, hits);
        EXPECT_TRUE(testing::hits_identical(expected, hits)) << "oracle, seed " << seed;
        trace_dacrt_reference(shuffled, rays, hits);
        EXPECT_TRUE(testing::hits_identical(expected, hits)) << "reference, seed " << seed;
        for (const testing::KernelSet& set : testing::kernel_sets()) {
            for (int threads : {1, 3}) {
                EXPECT_TRUE(testing::hits_identical(
                    expected, trace_in_arena(threads, shuffled, rays, DacrtOptions{}, set.kernels)))
                    << set.name << ", " << threads << " threads, seed " << seed;
            }
        }
    }
}

TEST(ParallelDacrt, RecordTablesOfOtherSizesAreRefused) {
    FlatScene flat = testing::make_soup(SoupKind::uniform, 10, 1);
    flat.prims.pop_back();
    const std::vector<Ray> rays = testing::random_rays(4, 1);
    std::vector<Hit> hits(rays.size());
    EXPECT_THROW(trace_dacrt(flat, rays, hits), std::invalid_argument);
    EXPECT_THROW(trace_dacrt_reference(flat, rays, hits), std::invalid_argument);
    EXPECT_THROW(trace_oracle(flat, rays, hits), std::invalid_argument);
}

INSTANTIATE_TEST_SUITE_P(Soups, ParallelSoups,
                         ::testing::Values(SoupKind::uniform, SoupKind::clustered,
                                           SoupKind::huge_and_tiny, SoupKind::duplicated,
                                           SoupKind::zero_area),
                         [](const auto& p) { return testing::to_string(p.param); });

// Every split the fast tracer offers gives the oracle's answers.
TEST(ParallelDacrt, EverySplitMatchesTheOracle) {
    for (SoupKind kind : {SoupKind::uniform, SoupKind::huge_and_tiny, SoupKind::thin_slab}) {
        const FlatScene flat = testing::make_soup(kind, 1500, 31);
        const auto rays = testing::mixed_rays(flat, 4000, 37);
        std::vector<Hit> expected(rays.size()), actual(rays.size());
        trace_oracle(flat, rays, expected);
        for (DacrtSplit split :
             {DacrtSplit::median, DacrtSplit::binned_sah, DacrtSplit::midpoint}) {
            for (bool isolate : {false, true}) {
                DacrtOptions options = eager_spawning();
                options.split = split;
                options.isolate_large_triangles = isolate;
                trace_dacrt(flat, rays, actual, options);
                EXPECT_TRUE(testing::hits_identical(expected, actual))
                    << testing::to_string(kind) << " split " << static_cast<int>(split)
                    << (isolate ? " isolating" : "");
            }
        }
    }
}

// Splits of many rays near the root run in parallel chunks of 8192 rays when there are
// threads to run them (above depth log2(threads)), and give the one-pass split's answers:
// the oracle's, for any thread count.
TEST(ParallelDacrt, SplitsInChunksChangeNothing) {
    const FlatScene flat = testing::make_soup(SoupKind::clustered, 3000, 59);
    const auto rays = testing::mixed_rays(flat, 40000, 61);
    std::vector<Hit> expected(rays.size());
    trace_oracle(flat, rays, expected);
    DacrtOptions everywhere;  // every split that spawns, if its depth allows
    everywhere.parallel_split_min_rays = 1;
    for (int threads : {1, 2, 3, 8, 17}) {
        for (const DacrtOptions& options : {DacrtOptions{}, everywhere}) {
            const auto [hits, stats, usable] = trace_counted(threads, flat, rays, options);
            EXPECT_TRUE(testing::hits_identical(expected, hits))
                << threads << " threads, min rays " << options.parallel_split_min_rays;
            // The root's at least, and only splits whose share of the threads is more than
            // one: the shares of a level's spawning splits add up to at most `usable`.
            if (usable == 1) {
                EXPECT_EQ(stats.chunked_splits, 0u);
            } else {
                EXPECT_GE(stats.chunked_splits, 1u) << threads << " threads";
                EXPECT_LE(stats.chunked_splits,
                          std::size_t(usable / 2) * options.parallel_max_depth)
                    << threads << " threads";
            }
        }
    }
}

// A floor's two large triangles, 40 wide at y = -1, under a cluster of `count` small ones
// in [-1, 1] x [y_low, y_low + 2] x [-1, 1].
std::vector<std::array<Vec3, 3>> floor_under_cluster(int count, float y_low, std::mt19937& rng) {
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    std::vector<std::array<Vec3, 3>> tris = {
        {Vec3{-20, -1, -20}, Vec3{20, -1, -20}, Vec3{20, -1, 20}},
        {Vec3{-20, -1, -20}, Vec3{20, -1, 20}, Vec3{-20, -1, 20}}};
    for (int i = 0; i < count; ++i) {
        const Vec3 a{2 * unit(rng) - 1, y_low + 2 * unit(rng), 2 * unit(rng) - 1};
        tris.push_back({a, a + Vec3{0.05f, 0.02f, 0}, a + Vec3{0, 0.03f, 0.05f}});
    }
    return tris;
}

// A child whose sibling is a leaf that ends soon keeps its parent's share of the threads, so
// that it splits in chunks too: here the root splits off a floor's two large triangles, a
// leaf of fewer pairs than the cluster of small triangles above it has triangles, which
// runs first on every thread. The answers stay the oracle's at every thread count, and
// where threads may help, the cluster's split runs in chunks as well as the root's (by
// depth alone, at two threads, the root's would be the only one).
TEST(ParallelDacrt, ChildBesideAShortLeafSplitsInChunks) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    const FlatScene flat = testing::make_flat(floor_under_cluster(6000, -1.0f, rng));
    std::vector<Ray> rays(2000);  // 4000 pairs with the floor, against 6000 small triangles
    for (Ray& ray : rays) {
        ray.origin = {2 * unit(rng) - 1, 5, 2 * unit(rng) - 1};
        ray.direction = {0.1f * (unit(rng) - 0.5f), -1, 0.1f * (unit(rng) - 0.5f)};
    }
    std::vector<Hit> expected(rays.size());
    trace_oracle(flat, rays, expected);
    DacrtOptions options;
    options.parallel_split_min_rays = 1;  // a split of so few rays in chunks too
    for (int threads : {1, 2, 3, 8}) {
        const auto [hits, stats, usable] = trace_counted(threads, flat, rays, options);
        EXPECT_TRUE(testing::hits_identical(expected, hits)) << threads << " threads";
        if (usable == 1) {
            EXPECT_EQ(stats.chunked_splits, 0u);
        } else {
            EXPECT_GE(stats.chunked_splits, 2u) << threads << " threads";
        }
    }
}

// Such a short leaf, where no other task runs, traces its rays in batches on every thread
// before its sibling, each batch lowering its own rays' keys with no lock. Here the floor's
// leaf has 12,000 rays, two batches, and a cluster of 30,000 small triangles above it. The
// near child is the side that most rays start on: rays from the cluster's low corner make
// the cluster the near child, those from its high corner the floor, whose hits then cull
// the cluster's copy. The answers are the reference's for any thread count, and the leaf
// runs on every thread wherever there is more than one.
TEST(ParallelDacrt, ShortLeafRunsFirstOnEveryThread) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    const FlatScene flat = testing::make_flat(floor_under_cluster(30000, 0.0f, rng));
    for (const float corner : {-1.0f, 0.0f}) {  // origins' x and z in [corner, corner + 1)
        std::vector<Ray> rays(12000);
        for (Ray& ray : rays) {
            ray.origin = {corner + unit(rng), 5, corner + unit(rng)};
            ray.direction = {0.1f * (unit(rng) - 0.5f), -1, 0.1f * (unit(rng) - 0.5f)};
        }
        std::vector<Hit> reference(rays.size());
        trace_dacrt_reference(flat, rays, reference);
        for (int threads : {1, 2, 3, 8, 17}) {
            const auto [hits, stats, usable] = trace_counted(threads, flat, rays, {});
            const std::string where = "rays from the corner at " + std::to_string(corner) +
                                      ", " + std::to_string(threads) + " threads";
            EXPECT_TRUE(testing::hits_identical(reference, hits)) << where;
            EXPECT_EQ(stats.leaves_on_every_thread, usable > 1 ? 1u : 0u) << where;
        }
    }
}

// The default scene's root splits off the room's large triangles, a leaf that nearly every
// ray tests: where other threads may run, that leaf lowers its keys with plain stores in a
// key window (key_window.h) until the other child's tasks write keys. Its answers are the
// reference's for any thread count, also with the window's leaf and the other child's
// first leaves small enough to meet (eager spawning), and no window opens at one thread.
TEST(ParallelDacrt, KeyWindowsChangeNothing) {
    const Scene scene = make_default_scene();
    const FlatScene flat = testing::flat_of(scene);
    const auto primary = testing::small_camera_rays(scene, 256, 144);
    std::vector<Hit> primary_reference(primary.size());
    trace_dacrt_reference(flat, primary, primary_reference);
    const auto reflect =
        secondary_rays(flat, primary, primary_reference, SecondaryKind::reflect, 0);
    std::vector<Hit> reflect_reference(reflect.size());
    trace_dacrt_reference(flat, reflect, reflect_reference);
    for (int threads : {1, 2, 3, 8, 17}) {
        for (const DacrtOptions& options : {DacrtOptions{}, eager_spawning()}) {
            for (const auto& [rays, reference] : {std::pair{&primary, &primary_reference},
                                                  std::pair{&reflect, &reflect_reference}}) {
                const auto [hits, stats, usable] = trace_counted(threads, flat, *rays, options);
                const bool window_size = rays->size() >= options.window_min_rays;
                EXPECT_TRUE(testing::hits_identical(*reference, hits))
                    << threads << " threads, " << rays->size() << " rays";
                EXPECT_EQ(stats.window_leaves > 0, usable > 1 && window_size)
                    << threads << " threads, " << rays->size() << " rays";
            }
        }
    }
}

// A split in chunks gives a child that keeps every ray its parent's stream instead of a
// copy. Two slabs of small triangles across x, one 16 wide in y and z and one 2 wide: rays
// along x through both, started on either side, from a patch 10 wide or 1 wide, make the
// root's near child keep every ray (started beside the wide slab, or through the narrow
// patch) or the far child alone (started beside the narrow slab). The answers stay the
// oracle's at every thread count.
TEST(ParallelDacrt, ChildrenThatKeepEveryRayChangeNothing) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    std::vector<std::array<Vec3, 3>> tris;
    for (const auto& [x, half_width] : {std::pair{-10.0f, 8.0f}, std::pair{9.0f, 1.0f}}) {
        for (int i = 0; i < 400; ++i) {
            const Vec3 a{x + unit(rng), half_width * (2 * unit(rng) - 1),
                         half_width * (2 * unit(rng) - 1)};
            tris.push_back({a, a + Vec3{0.1f, 0.3f, 0}, a + Vec3{0, 0.1f, 0.3f}});
        }
    }
    const FlatScene flat = testing::make_flat(tris);
    for (const auto& [start_x, patch] : {std::pair{20.0f, 5.0f}, std::pair{-20.0f, 5.0f},
                                          std::pair{20.0f, 0.5f}}) {
        std::vector<Ray> rays(6000);
        for (Ray& ray : rays) {
            ray.origin = {start_x, patch * (2 * unit(rng) - 1), patch * (2 * unit(rng) - 1)};
            ray.direction = {start_x > 0 ? -1.0f : 1.0f, 0.02f * (unit(rng) - 0.5f),
                             0.02f * (unit(rng) - 0.5f)};
        }
        std::vector<Hit> expected(rays.size());
        trace_oracle(flat, rays, expected);
        for (int threads : {1, 2, 3, 8}) {
            const auto [hits, stats, usable] =
                trace_counted(threads, flat, rays, eager_spawning());
            const std::string where = "rays from x = " + std::to_string(start_x) + ", patch " +
                                      std::to_string(patch) + ", " + std::to_string(threads) +
                                      " threads";
            EXPECT_TRUE(testing::hits_identical(expected, hits)) << where;
            EXPECT_EQ(stats.chunked_in_place > 0, usable > 1) << where;
        }
    }
}

// Degenerate scenes: every centroid equal, or every triangle huge and nested, so no split
// separates anything. The depth stays bounded and the answers exact. Every ray passes both
// children's boxes, so the splits that copy rays would hold a copy of every ray per level:
// the factor bounds what they hold, and past it the splits filter in place.
TEST(ParallelDacrt, DegenerateScenesStayBoundedAndExact) {
    std::vector<std::array<Vec3, 3>> same_centroid, nested;
    for (int i = 0; i < 2000; ++i) {
        const float a = 0.001f * float(i);
        same_centroid.push_back({Vec3{-1 - a, -1, 0}, Vec3{1 + a, -1, 0}, Vec3{0, 2, 0}});
        const float s = 1.0f + 0.01f * float(i);
        nested.push_back({Vec3{-s, -s, -s + a}, Vec3{s, -s, s}, Vec3{0, s, 0}});
    }
    for (const auto& tris : {same_centroid, nested}) {
        const FlatScene flat = testing::make_flat(tris);
        const auto rays = testing::mixed_rays(flat, 3000, 41);
        std::vector<Hit> expected(rays.size()), actual(rays.size());
        trace_oracle(flat, rays, expected);
        for (std::size_t factor : {1, 2, 5}) {
            DacrtOptions options;
            options.serial_copy_factor = factor;
            const DacrtStats stats = trace_dacrt(flat, rays, actual, options);
            EXPECT_TRUE(testing::hits_identical(expected, actual)) << "factor " << factor;
            EXPECT_LE(stats.max_depth, options.balanced_below_depth + 12);
            EXPECT_GT(stats.copied_splits, 0u) << "factor " << factor;
            EXPECT_LE(stats.most_copied, factor * rays.size()) << "factor " << factor;
        }
    }
}

// Few rays among many triangles: the cost rule turns nodes into leaves early (fewer, larger
// leaves, more pair tests), and the answers stay the oracle's with it on and off.
TEST(ParallelDacrt, CostRuleMakesEarlierLeavesWithTheSameAnswers) {
    for (SoupKind kind : {SoupKind::uniform, SoupKind::clustered}) {
        const FlatScene flat = testing::make_soup(kind, 4000, 41);
        const auto rays = testing::mixed_rays(flat, 400, 43);
        std::vector<Hit> expected(rays.size()), by_cost(rays.size()), thesis(rays.size());
        trace_oracle(flat, rays, expected);
        DacrtOptions thesis_rule;
        thesis_rule.leaf_cost_ratio = 0;
        const DacrtStats cost_stats = trace_dacrt(flat, rays, by_cost, DacrtOptions{});
        const DacrtStats thesis_stats = trace_dacrt(flat, rays, thesis, thesis_rule);
        EXPECT_TRUE(testing::hits_identical(expected, by_cost)) << testing::to_string(kind);
        EXPECT_TRUE(testing::hits_identical(expected, thesis)) << testing::to_string(kind);
        EXPECT_LT(cost_stats.leaves, thesis_stats.leaves) << testing::to_string(kind);
        EXPECT_GT(cost_stats.pair_tests, thesis_stats.pair_tests) << testing::to_string(kind);
    }
}

// leaf_cost_max_work caps the leaves by cost: a cap of one pair leaves the thesis's rule
// alone, and a larger cap only turns more subtrees into single leaves, each of which tests
// at least the pairs its subtree did. On one thread the culling order is fixed, so the
// counts move one way only; the answers are the oracle's at every cap. (Under
// ThreadSanitizer a fork runs on its own thread whatever the arena, task_sync.h, and the
// culling order varies: there the answers alone are checked.)
TEST(ParallelDacrt, CostRuleCapBoundsItsLeaves) {
    const FlatScene flat = testing::make_soup(SoupKind::clustered, 6000, 59);
    const auto rays = testing::mixed_rays(flat, 1500, 61);
    std::vector<Hit> expected(rays.size());
    trace_oracle(flat, rays, expected);
    DacrtOptions thesis_rule;
    thesis_rule.leaf_cost_ratio = 0;
    const CountedTrace thesis = trace_counted(1, flat, rays, thesis_rule);
    const bool one_thread = thesis.usable == 1;
    DacrtStats previous = thesis.stats;
    for (std::size_t cap : {std::size_t{1}, std::size_t{1} << 10, std::size_t{1} << 13,
                            std::size_t{1} << 16}) {
        DacrtOptions options;
        options.leaf_cost_max_work = cap;
        const CountedTrace capped = trace_counted(1, flat, rays, options);
        EXPECT_TRUE(testing::hits_identical(expected, capped.hits)) << "cap " << cap;
        if (!one_thread) continue;
        EXPECT_LE(capped.stats.leaves, previous.leaves) << "cap " << cap;
        EXPECT_GE(capped.stats.pair_tests, previous.pair_tests) << "cap " << cap;
        if (cap == 1) {
            EXPECT_EQ(capped.stats.leaves, thesis.stats.leaves);
            EXPECT_EQ(capped.stats.pair_tests, thesis.stats.pair_tests);
        }
        previous = capped.stats;
    }
    if (one_thread) {
        EXPECT_LT(previous.leaves, thesis.stats.leaves);  // the rule acts
    }
}

// triangles_split counts every triangle of every node that splits: the root's all, and
// never more than all of them per level. Fewer leaves (the cost rule) split fewer.
TEST(ParallelDacrt, CountsTheTrianglesOfEverySplit) {
    const FlatScene flat = testing::make_soup(SoupKind::uniform, 4000, 47);
    const auto rays = testing::mixed_rays(flat, 3000, 53);
    std::vector<Hit> hits(rays.size());
    DacrtOptions thesis_rule;
    thesis_rule.leaf_cost_ratio = 0;
    for (DacrtSplit split : {DacrtSplit::midpoint, DacrtSplit::binned_sah}) {
        DacrtOptions by_cost;
        by_cost.split = thesis_rule.split = split;
        const DacrtStats cost_stats = trace_dacrt(flat, rays, hits, by_cost);
        const DacrtStats thesis_stats = trace_dacrt(flat, rays, hits, thesis_rule);
        for (const DacrtStats& stats : {cost_stats, thesis_stats}) {
            EXPECT_GE(stats.triangles_split, flat.size());
            EXPECT_LE(stats.triangles_split, flat.size() * stats.max_depth);
        }
        EXPECT_LT(cost_stats.triangles_split, thesis_stats.triangles_split);
    }
}

// A workspace reused across calls of different sizes and scenes gives the answers a fresh
// one gives.
TEST(ParallelDacrt, ReusedWorkspaceChangesNothing) {
    DacrtWorkspace workspace;
    for (std::size_t round = 0; round < 6; ++round) {
        const std::size_t triangles = round % 2 ? 300 : 1200, count = 500 + 1700 * (round % 3);
        const FlatScene flat = testing::make_soup(SoupKind::uniform, triangles, round);
        const auto rays = testing::mixed_rays(flat, count, round + 100);
        std::vector<Hit> fresh(rays.size()), reused(rays.size());
        trace_dacrt(flat, rays, fresh, eager_spawning());
        trace_dacrt(flat, rays, reused, eager_spawning(), workspace);
        EXPECT_TRUE(testing::hits_identical(fresh, reused)) << "round " << round;
    }
}

TEST(ParallelDacrt, InvalidRaysAndLimitsMatchTheReference) {
    const FlatScene flat = testing::make_soup(SoupKind::uniform, 500, 2);
    auto rays = testing::random_rays(3000, 5);
    for (std::size_t i = 0; i < rays.size(); i += 7) rays[i].origin.x = std::nanf("");
    for (std::size_t i = 3; i < rays.size(); i += 11) rays[i].tfar = -0.0f;
    std::vector<Hit> expected(rays.size()), actual(rays.size());
    trace_dacrt_reference(flat, rays, expected);
    trace_dacrt(flat, rays, actual, eager_spawning());
    EXPECT_TRUE(testing::hits_identical(expected, actual));
}

// The regression users build on: a scene's hit file digest is the same for every thread
// count, every run.
TEST(ParallelDacrt, DefaultSceneDigestIndependentOfThreads) {
    const Scene scene = make_default_scene();
    const FlatScene flat = testing::flat_of(scene);
    Camera camera = scene.camera;
    camera.width = 320;
    camera.height = 180;
    const auto primary = camera_rays(camera);
    std::vector<Hit> reference(primary.size());
    trace_dacrt_reference(flat, primary, reference);
    const auto reflect = secondary_rays(flat, primary, reference, SecondaryKind::reflect, 0);
    std::vector<Hit> reflect_reference(reflect.size());
    trace_dacrt_reference(flat, reflect, reflect_reference);
    for (int run = 0; run < 2; ++run) {
        for (int threads : {1, 2, 3, 8, 17}) {
            EXPECT_EQ(hits_digest(trace_in_arena(threads, flat, primary, {})), hits_digest(reference))
                << threads << " threads";
            EXPECT_EQ(hits_digest(trace_in_arena(threads, flat, reflect, eager_spawning())),
                      hits_digest(reflect_reference))
                << threads << " threads";
        }
    }
}

}  // namespace
}  // namespace glint
