// Built-in scenes: their definitions, and the tracer against the oracle on them.

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "glint/builtin_scenes.h"
#include "glint/camera_rays.h"
#include "glint/dacrt.h"
#include "glint/oracle.h"
#include "test_support.h"

namespace glint {
namespace {

TEST(DefaultScene, IsAReflectiveObjectInTheRoom) {
    const Scene scene = make_default_scene();
    EXPECT_NO_THROW(validate(scene));
    EXPECT_GE(scene.triangle_count(), 2000u);
    EXPECT_LE(scene.triangle_count(), 10000u);
    bool reflective = false;
    for (const Material& m : scene.materials) reflective |= m.reflectivity > 0;
    EXPECT_TRUE(reflective);
}

TEST(DefaultScene, DacrtMatchesOracle) { testing::expect_scene_matches_oracle(make_default_scene()); }

TEST(Room, TwelveTrianglesInTheDefinedOrder) {
    Scene scene;
    append_room(scene);
    const FlatScene flat = testing::flat_of(scene);
    ASSERT_EQ(flat.size(), 12u);
    const Vec3 c[8] = {{-4, 0, -4}, {4, 0, -4}, {4, 0, 4}, {-4, 0, 4},
                       {-4, 5, -4}, {4, 5, -4}, {4, 5, 4}, {-4, 5, 4}};
    const int order[12][3] = {{0, 3, 2}, {0, 2, 1}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                              {3, 7, 6}, {3, 6, 2}, {0, 4, 7}, {0, 7, 3}, {1, 2, 6}, {1, 6, 5}};
    for (int i = 0; i < 12; ++i) {
        const FullTriangle t = flat.full(i);
        const Vec3 v[3] = {t.v0, t.v1, t.v2};
        for (int k = 0; k < 3; ++k) {
            EXPECT_EQ(v[k].x, c[order[i][k]].x) << "triangle " << i;
            EXPECT_EQ(v[k].y, c[order[i][k]].y) << "triangle " << i;
            EXPECT_EQ(v[k].z, c[order[i][k]].z) << "triangle " << i;
        }
    }
}

TEST(Scenes, UnknownNamesAreErrors) {
    EXPECT_THROW(load_scene("dragon-room:5"), std::runtime_error);
    EXPECT_THROW(load_scene("dragon-room"), std::runtime_error);
    EXPECT_THROW(load_scene("no-such-scene"), std::runtime_error);
}

}  // namespace
}  // namespace glint
