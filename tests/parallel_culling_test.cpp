// A split that spawns must cull like a serial one when nothing runs beside it: the near
// child runs first, and the far child's copy of its rays, filtered before the near child's
// hits, takes their bounds from the shared keys when it starts. Nothing but the work depends
// on it (the answers are checked everywhere else), so this is measured in pair and box tests
// at one thread, where the schedule is fixed: spawning as usual against spawning nowhere.
// (Needs the fetched dragons: ctest runs scripts/fetch-models first.)

#include <gtest/gtest.h>

#include <tbb/task_arena.h>

#include "dacrt_with_kernels.h"
#include "glint/builtin_scenes.h"
#include "glint/camera_rays.h"
#include "glint/dacrt.h"
#include "kernel_sets.h"
#include "test_support.h"

namespace glint {
namespace {

// A scene's camera rays at 320x180 (most of them stop at the first surface), traced at one
// thread, where the schedule is fixed, with the default options and with `other`, by every
// kernel set of kernel_sets.h: how much a bound culls depends on the leaves' width, and the
// 16-lane kernels run on every host with AVX2, as pairs of AVX2 vectors where there is no
// AVX-512 (with the same counts).
struct OneThreadTraces {
    std::string name;  // the scene's and the kernel set's
    std::size_t lanes = 0;
    std::vector<Hit> default_hits, other_hits;
    DacrtStats default_stats, other_stats;
};

std::vector<OneThreadTraces> trace_at_one_thread(const char* scene_name,
                                                 const DacrtOptions& other) {
    Scene scene = load_scene(scene_name);
    scene.camera.width = 320;
    scene.camera.height = 180;
    const FlatScene flat = testing::flat_of(scene);
    const std::vector<Ray> rays = camera_rays(scene.camera);
    std::vector<OneThreadTraces> all;
    tbb::task_arena one_thread(1);
    for (const testing::KernelSet& set : testing::kernel_sets()) {
        OneThreadTraces& t = all.emplace_back();
        t.name = std::string(scene_name) + ", " + set.name;
        t.lanes = set.kernels.lanes;
        t.default_hits.resize(rays.size());
        t.other_hits.resize(rays.size());
        one_thread.execute([&] {
            DacrtWorkspace workspace;
            t.default_stats = trace_dacrt_with(flat, rays, t.default_hits, DacrtOptions{},
                                               workspace, set.kernels);
            t.other_stats = trace_dacrt_with(flat, rays, t.other_hits, other, workspace,
                                             set.kernels);
        });
    }
    return all;
}

TEST(SpawnedSplits, CullAsSerialOnesAtOneThread) {
    for (const char* name : {"default", "dragon-room:3"}) {
        DacrtOptions serial;
        serial.parallel_max_depth = 0;
        for (const OneThreadTraces& t : trace_at_one_thread(name, serial)) {
            EXPECT_TRUE(testing::hits_identical(t.other_hits, t.default_hits)) << t.name;
            // The trees are the same; only the culling can differ. When the far child ran
            // first and kept its copy's bounds, these ratios were 1.04 and 1.36 (pairs) and
            // 1.33 and 1.07 (boxes), with AVX2.
            EXPECT_LE(double(t.default_stats.pair_tests),
                      1.02 * double(t.other_stats.pair_tests))
                << t.name;
            EXPECT_LE(double(t.default_stats.box_tests), 1.06 * double(t.other_stats.box_tests))
                << t.name;
        }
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
        for (const OneThreadTraces& t : trace_at_one_thread(name, in_place)) {
            const DacrtStats& copying = t.default_stats;
            const DacrtStats& placed = t.other_stats;
            EXPECT_TRUE(testing::hits_identical(t.other_hits, t.default_hits)) << t.name;
            EXPECT_GT(copying.copied_splits, 0u) << t.name;
            EXPECT_EQ(placed.copied_splits, 0u) << t.name;
            EXPECT_EQ(placed.most_copied, 0u) << t.name;
            // Measured, pair tests: 0.985 to 1.011 times up to 8 lanes, on both scenes. At 16
            // lanes the leaves are larger (the cost rule scales with the width), so a ray
            // culled one level later meets a leaf more often: 0.999 and 1.073. (Copying
            // still paid there: on the AVX-512 host, dragon-room's frames at 2 threads took
            // 0.5-4% less time than with serial_copy_factor 0, and the same at 1 thread.)
            // Box tests: 1.005 to 1.017.
            const double pair_bound = t.lanes < 16 ? 1.03 : 1.10;
            EXPECT_LE(double(copying.pair_tests), pair_bound * double(placed.pair_tests))
                << t.name;
            EXPECT_LE(double(copying.box_tests), 1.03 * double(placed.box_tests)) << t.name;
        }
    }
}

}  // namespace
}  // namespace glint
