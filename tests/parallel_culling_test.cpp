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

// A scene's camera rays at 320x180 (most of them stop at the first surface), traced at one
// thread, where the schedule is fixed, with the default options and with `other`.
struct OneThreadTraces {
    std::vector<Hit> default_hits, other_hits;
    DacrtStats default_stats, other_stats;
};

OneThreadTraces trace_at_one_thread(const char* scene_name, const DacrtOptions& other) {
    Scene scene = load_scene(scene_name);
    scene.camera.width = 320;
    scene.camera.height = 180;
    const FlatScene flat = testing::flat_of(scene);
    const std::vector<Ray> rays = camera_rays(scene.camera);
    OneThreadTraces traces{std::vector<Hit>(rays.size()), std::vector<Hit>(rays.size()), {}, {}};
    tbb::task_arena one_thread(1);
    one_thread.execute([&] {
        traces.default_stats = trace_dacrt(flat, rays, traces.default_hits, DacrtOptions{});
        traces.other_stats = trace_dacrt(flat, rays, traces.other_hits, other);
    });
    return traces;
}

TEST(SpawnedSplits, CullAsSerialOnesAtOneThread) {
    for (const char* name : {"default", "dragon-room:3"}) {
        DacrtOptions serial;
        serial.parallel_max_depth = 0;
        const OneThreadTraces t = trace_at_one_thread(name, serial);
        EXPECT_TRUE(testing::hits_identical(t.other_hits, t.default_hits)) << name;
        // The trees are the same; only the culling can differ. When the far child ran first
        // and kept its copy's bounds, these ratios were 1.04 and 1.36 (pairs) and 1.33 and
        // 1.07 (boxes).
        EXPECT_LE(double(t.default_stats.pair_tests), 1.02 * double(t.other_stats.pair_tests))
            << name;
        EXPECT_LE(double(t.default_stats.box_tests), 1.06 * double(t.other_stats.box_tests))
            << name;
    }
}

// A split that does not spawn filters for both children in one pass where its stream is not
// needed afterwards (DacrtOptions::serial_copy_factor), so the far child's rays are filtered
// before the near child's hits lower their bounds, and those hits cull them one level later
// than in place. That must cost little extra work, measured as above.
TEST(CopyingSplits, CullAlmostAsInPlaceAtOneThread) {
    for (const char* name : {"default", "dragon-room:3"}) {
        DacrtOptions in_place;
        in_place.serial_copy_factor = 0;
        const OneThreadTraces t = trace_at_one_thread(name, in_place);
        const DacrtStats& copying = t.default_stats;
        const DacrtStats& placed = t.other_stats;
        EXPECT_TRUE(testing::hits_identical(t.other_hits, t.default_hits)) << name;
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
