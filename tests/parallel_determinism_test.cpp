// The task-parallel tracer: identical to the serial reference and the oracle, bit for bit,
// for any thread count (also oversubscribed) and any spawn cutoff, and across runs.

#include <gtest/gtest.h>

#include <tbb/task_arena.h>

#include "glint/builtin_scenes.h"
#include "glint/camera_rays.h"
#include "glint/dacrt.h"
#include "glint/oracle.h"
#include "glint/ray_file.h"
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

// Spawn at every node that has two rays: the most concurrency a small case can have.
DacrtOptions eager_spawning() {
    DacrtOptions o;
    o.parallel_min_work = 1;
    o.parallel_min_rays = 2;
    return o;
}

class ParallelSoups : public ::testing::TestWithParam<SoupKind> {};

TEST_P(ParallelSoups, EqualsOracleForEveryThreadCount) {
    const FlatScene flat = testing::make_soup(GetParam(), 2000, 17);
    const auto rays = testing::mixed_rays(flat, 6000, 23);
    std::vector<Hit> expected(rays.size());
    trace_oracle(flat, rays, expected);
    for (int threads : {1, 2, 3, 8, 17}) {
        for (const DacrtOptions& options : {DacrtOptions{}, eager_spawning()}) {
            EXPECT_TRUE(testing::hits_identical(expected, trace_in_arena(threads, flat, rays, options)))
                << threads << " threads, min work " << options.parallel_min_work;
        }
    }
}

INSTANTIATE_TEST_SUITE_P(Soups, ParallelSoups,
                         ::testing::Values(SoupKind::uniform, SoupKind::clustered,
                                           SoupKind::huge_and_tiny, SoupKind::duplicated,
                                           SoupKind::zero_area),
                         [](const auto& p) { return testing::to_string(p.param); });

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
