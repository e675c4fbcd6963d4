// dragon-room:N against its written definition and against the oracle (needs the fetched
// dragons: ctest runs scripts/fetch-models first).

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "double_precision_check.h"
#include "glint/builtin_scenes.h"
#include "glint/oracle.h"
#include "glint/ray_file.h"
#include "test_support.h"

namespace glint {
namespace {

// Rebuilds dragon-room:4's dragon with an independent parser (istream >> double) and checks
// the definition bit for bit: scale, centring, face order, then the room's twelve.
TEST(DragonRoom, MatchesItsDefinition) {
    const Scene scene = load_scene("dragon-room:4");
    const FlatScene flat = testing::flat_of(scene);
    ASSERT_EQ(flat.size(), 11102u + 12u);

    std::ifstream in(default_models_dir() / "dragon_4.ply");
    ASSERT_TRUE(in);
    std::string line;
    std::size_t vertices = 0, faces = 0;
    while (std::getline(in, line) && line != "end_header") {
        std::istringstream words(line);
        std::string a, b;
        words >> a >> b;
        if (a == "element" && b == "vertex") words >> vertices;
        if (a == "element" && b == "face") words >> faces;
    }
    ASSERT_EQ(faces, 11102u);
    std::vector<std::array<double, 3>> p(vertices);
    double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
    for (auto& v : p) {
        in >> v[0] >> v[1] >> v[2];
        for (int a = 0; a < 3; ++a) {
            lo[a] = std::min(lo[a], v[a]);
            hi[a] = std::max(hi[a], v[a]);
        }
    }
    const double s = 2.0 / std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
    const auto expected = [&](std::size_t i) {
        return Vec3{float((p[i][0] - (lo[0] + hi[0]) / 2) * s), float((p[i][1] - lo[1]) * s),
                    float((p[i][2] - (lo[2] + hi[2]) / 2) * s)};
    };
    std::size_t mismatches = 0;
    for (std::size_t f = 0; f < faces; ++f) {
        int n = 0;
        std::size_t idx[3];
        in >> n >> idx[0] >> idx[1] >> idx[2];
        ASSERT_EQ(n, 3);
        const std::array<Vec3, 3> got = flat.vertices(static_cast<std::uint32_t>(f));
        for (int k = 0; k < 3; ++k) {
            const Vec3 want = expected(idx[k]);
            mismatches += (got[k].x != want.x || got[k].y != want.y || got[k].z != want.z) ? 1 : 0;
        }
    }
    EXPECT_EQ(mismatches, 0u);
    EXPECT_EQ(flat.full(11102).v0.x, -4.0f);  // the room follows the dragon: floor (0,3,2)
    EXPECT_EQ(flat.full(11102).v1.z, 4.0f);
    EXPECT_GT(flat.materials[flat.full(0).material].reflectivity, 0.0f);

    const Camera& cam = scene.camera;
    EXPECT_EQ(cam.width, 1280);
    EXPECT_EQ(cam.height, 720);
    EXPECT_EQ(cam.eye.z, 4.0f);
    EXPECT_EQ(cam.tnear, 1e-3f);
}

TEST(DragonRoom, DacrtMatchesOracle) { testing::expect_scene_matches_oracle(load_scene("dragon-room:4")); }

// The dragon's 11,102 triangles against the independent judge in double precision
// (double_precision_check.h): its camera rays, and the reflection and diffuse rays of its
// pixels.
TEST(DragonRoom, RightInDoublePrecision) {
    testing::expect_scene_right_in_double_precision(load_scene("dragon-room:4"), 96, 54, 300);
}

// The acceptance run: a million random rays through glint trace on the full dragon,
// checked against the oracle on a sample.
TEST(DragonRoom, MillionRandomRaysOnTheFullDragon) {
    const auto dir = testing::fresh_temp_dir("million");
    auto rays = testing::random_rays(1000000, 2024, 3.9f);
    for (Ray& r : rays) r.origin.y = r.origin.y * 0.6f + 2.5f;  // inside the room
    write_rays(dir / "m.rays", rays);
    const auto run = testing::run_glint("trace --scene dragon-room:1 --rays '" + (dir / "m.rays").string() +
                                        "' --out '" + (dir / "m.hits").string() + "' --json");
    ASSERT_EQ(run.status, 0) << run.output;
    EXPECT_NE(run.output.find("\"triangles\":871426"), std::string::npos) << run.output;
    const auto hits = read_hits(dir / "m.hits");
    ASSERT_EQ(hits.size(), rays.size());

    const Scene scene = load_scene("dragon-room:1");
    const FlatScene flat = testing::flat_of(scene);
    std::size_t dragon_hits = 0;
    for (std::size_t i = 0; i < rays.size(); i += 2500) {  // 400 rays
        const Hit expected = trace_oracle_one(flat, rays[i]);
        EXPECT_TRUE(testing::hits_identical(std::span(&expected, 1), std::span(&hits[i], 1))) << "ray " << i;
        dragon_hits += expected.prim < 871414 ? 1 : 0;
    }
    EXPECT_GT(dragon_hits, 0u) << "the sample should include dragon hits";
}

}  // namespace
}  // namespace glint
