// The parallel tracer judged by an independent test in double precision
// (double_precision_check.h): on random soups of every kind, far from the origin, with
// short directions and on the default scene's own rays, every answer is one that exact
// arithmetic allows, and most rays have one right answer only, which is the one given.

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "double_precision_check.h"
#include "glint/builtin_scenes.h"
#include "glint/camera_rays.h"
#include "glint/dacrt.h"
#include "test_support.h"

namespace glint {
namespace {

using testing::SoupKind;

class SoupInDoublePrecision : public ::testing::TestWithParam<SoupKind> {};

TEST_P(SoupInDoublePrecision, EveryAnswerIsRight) {
    const SoupKind kind = GetParam();
    const FlatScene flat = testing::make_soup(kind, 1500, 41);
    const std::vector<Ray> rays = testing::mixed_rays(flat, 3000, 42);
    // A duplicated triangle leaves its rays two right answers (the tie rule picks one).
    const std::size_t min_decided = rays.size() / (kind == SoupKind::duplicated ? 10 : 5);
    testing::expect_right_in_double_precision(flat, rays, min_decided, testing::to_string(kind));
}

INSTANTIATE_TEST_SUITE_P(Kinds, SoupInDoublePrecision,
                         ::testing::Values(SoupKind::uniform, SoupKind::clustered,
                                           SoupKind::thin_slab, SoupKind::huge_and_tiny,
                                           SoupKind::duplicated, SoupKind::zero_area),
                         [](const auto& kind) { return testing::to_string(kind.param); });

// Far from the origin the float test loses bits to o - v0; short directions make t large.
TEST(MovedSoupInDoublePrecision, FarFromTheOriginAndShortDirections) {
    const FlatScene base = testing::make_soup(SoupKind::clustered, 1500, 43);
    const std::vector<Ray> base_rays = testing::mixed_rays(base, 3000, 44);
    for (const auto& [offset, scale, shorter_by] :
         {std::tuple{Vec3{2e4f, -5e3f, 1e3f}, 1.0f, 0}, std::tuple{Vec3{3e5f, 0, -3e5f}, 100.0f, 0},
          std::tuple{Vec3{0.25f, 0, 0}, 1e-3f, 0}, std::tuple{Vec3{0, 0, 0}, 1.0f, 60}}) {
        auto [flat, rays] = testing::moved_case(base, base_rays, offset, scale);
        for (Ray& r : rays) {
            r.direction = {std::ldexp(r.direction.x, -shorter_by),
                           std::ldexp(r.direction.y, -shorter_by),
                           std::ldexp(r.direction.z, -shorter_by)};
            r.tnear = std::ldexp(r.tnear, shorter_by);
            r.tfar = std::ldexp(r.tfar, shorter_by);
        }
        std::ostringstream where;
        where << "offset " << offset.x << ", scale " << scale << ", directions x 2^-" << shorter_by;
        testing::expect_right_in_double_precision(flat, rays, rays.size() / 5, where.str());
    }
}

// The default scene's camera rays, their reflection and diffuse rays, and rays from inside
// the room: what the renderer traces.
TEST(SceneInDoublePrecision, DefaultScene) {
    const Scene scene = load_scene("default");
    testing::expect_scene_right_in_double_precision(scene, 128, 72, 100);
    const FlatScene flat = testing::flat_of(scene);
    std::vector<Ray> inside = testing::random_rays(3000, 45, 3.5f);
    for (Ray& r : inside) {
        r.origin.y = r.origin.y * 0.6f + 2.5f;
        r.tnear = 0;
        r.tfar = kInfinity;
    }
    testing::expect_right_in_double_precision(flat, inside, inside.size() * 9 / 10,
                                              "rays inside the room");
}

}  // namespace
}  // namespace glint
