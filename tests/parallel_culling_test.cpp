// A split that spawns must cull like a serial one when nothing runs beside it: the near
// child runs first, and the far child's copy of its rays, filtered before the near child's
// hits, takes their bounds from the shared keys when it starts. Nothing but the work depends
// on it (the answers are checked everywhere else), so this is measured in pair and box tests
// at one thread, where the schedule is fixed: spawning as usual against spawning nowhere.
// (Needs the fetched dragons: ctest runs scripts/fetch-models first.)

#include <gtest/gtest.h>

#include <tbb/task_arena.h>

#include "glint/builtin_scenes.h"
#include "glint/camera_rays.h"
#include "glint/dacrt.h"
#include "test_support.h"

namespace glint {
namespace {

TEST(SpawnedSplits, CullAsSerialOnesAtOneThread) {
    for (const char* name : {"default", "dragon-room:3"}) {
        Scene scene = load_scene(name);
        scene.camera.width = 320;  // camera rays: most of them stop at the first surface
        scene.camera.height = 180;
        const FlatScene flat = testing::flat_of(scene);
        const std::vector<Ray> rays = camera_rays(scene.camera);

        DacrtOptions serial;
        serial.parallel_max_depth = 0;
        std::vector<Hit> spawned_hits(rays.size()), serial_hits(rays.size());
        DacrtStats spawned_stats, serial_stats;
        tbb::task_arena one_thread(1);
        one_thread.execute([&] {
            spawned_stats = trace_dacrt(flat, rays, spawned_hits, DacrtOptions{});
            serial_stats = trace_dacrt(flat, rays, serial_hits, serial);
        });
        EXPECT_TRUE(testing::hits_identical(serial_hits, spawned_hits)) << name;
        // The trees are the same; only the culling can differ. When the far child ran first
        // and kept its copy's bounds, these ratios were 1.04 and 1.36 (pairs) and 1.33 and
        // 1.07 (boxes).
        EXPECT_LE(double(spawned_stats.pair_tests), 1.02 * double(serial_stats.pair_tests))
            << name;
        EXPECT_LE(double(spawned_stats.box_tests), 1.06 * double(serial_stats.box_tests))
            << name;
    }
}

// A split that does not spawn filters for both children in one pass where its stream is not
// needed afterwards (DacrtOptions::serial_copy_factor), so the far child's rays are filtered
// before the near child's hits lower their bounds, and those hits cull them one level later
// than in place. That must cost little extra work, measured as above.
TEST(CopyingSplits, CullAlmostAsInPlaceAtOneThread) {
    for (const char* name : {"default", "dragon-room:3"}) {
        Scene scene = load_scene(name);
        scene.camera.width = 320;
        scene.camera.height = 180;
        const FlatScene flat = testing::flat_of(scene);
        const std::vector<Ray> rays = camera_rays(scene.camera);

        DacrtOptions in_place;
        in_place.serial_copy_factor = 0;
        std::vector<Hit> copying_hits(rays.size()), in_place_hits(rays.size());
        DacrtStats copying, placed;
        tbb::task_arena one_thread(1);
        one_thread.execute([&] {
            copying = trace_dacrt(flat, rays, copying_hits, DacrtOptions{});
            placed = trace_dacrt(flat, rays, in_place_hits, in_place);
        });
        EXPECT_TRUE(testing::hits_identical(in_place_hits, copying_hits)) << name;
        EXPECT_GT(copying.copied_splits, 0u) << name;
        EXPECT_EQ(placed.copied_splits, 0u) << name;
        EXPECT_EQ(placed.most_copied, 0u) << name;
        // Measured: 1.013 and 0.979 times the pair tests, 1.012 times the box tests on both.
        EXPECT_LE(double(copying.pair_tests), 1.03 * double(placed.pair_tests)) << name;
        EXPECT_LE(double(copying.box_tests), 1.03 * double(placed.box_tests)) << name;
    }
}

}  // namespace
}  // namespace glint
