// glint render and glint view as a user runs them: PNGs of a moving scene that match the
// CPU reference, stage timings, a bounded window under Xvfb, and options that are rejected.

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "gl_test_support.h"
#include "glint/animation.h"
#include "glint/builtin_scenes.h"
#include "glint/reference_renderer.h"
#include "test_support.h"

namespace glint {
namespace {

using testing::run_glint;

class AppRender : public ::testing::Test {
protected:
    void SetUp() override { dir_ = testing::fresh_temp_dir("app-render"); }
    std::string path(const std::string& name) const { return testing::shell_quoted(dir_ / name); }
    std::filesystem::path dir_;
};

TEST_F(AppRender, WritesEveryFrameOfAMovingSceneAndItsTimings) {
    const auto r = run_glint("render default --animate turn --frames 3 --size 160 90 --no-pbo -o " +
                             path("f%02d.png") + " --stats " + path("stats.json"));
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("frame 3/3"), std::string::npos) << r.output;  // the progress line

    // Each frame is the scene at its own time, as the CPU reference renders it.
    const Scene base = make_default_scene();
    Camera camera = base.camera;
    camera.width = 160;
    camera.height = 90;
    Image previous;
    for (int k = 0; k < 3; ++k) {
        const Image frame = read_png(dir_ / ("f0" + std::to_string(k) + ".png"));
        ASSERT_EQ(frame.width, 160);
        ASSERT_EQ(frame.height, 90);
        Scene scene;
        animate(base, Animation::turn, k / 30.0, scene);
        const ReferenceFrame reference = render_reference(scene, camera);
        EXPECT_TRUE(testing::images_match("app-turn-" + std::to_string(k), frame, reference.image,
                                          2, 0.99, reference.silhouette));
        if (k > 0) {
            EXPECT_NE(frame.rgb, previous.rgb) << "frame " << k << " did not move";
        }
        previous = frame;
    }

    std::ifstream in(dir_ / "stats.json");
    std::stringstream text;
    text << in.rdbuf();
    const std::string json = text.str();
    for (const char* key : {"\"frame\":2", "\"gbuffer\"", "\"readback\"", "\"ray_generation\"",
                            "\"trace\"", "\"packing\"", "\"upload\"", "\"rbuffer\"", "\"final\""}) {
        EXPECT_NE(json.find(key), std::string::npos) << key << " missing from " << json;
    }
}

TEST_F(AppRender, ReadsOptionsFromAConfigFile) {
    testing::write_text(dir_ / "glint.toml",
                        "[render]\nsize = [96, 54]\nbounces = 0\nanimate = \"wave\"\n");
    const auto r = run_glint("render -c " + path("glint.toml") + " -o " + path("c.png"));
    ASSERT_EQ(r.status, 0) << r.output;
    const Image image = read_png(dir_ / "c.png");
    EXPECT_EQ(image.width, 96);
    EXPECT_EQ(image.height, 54);
    // The command line wins over the file.
    ASSERT_EQ(run_glint("render -c " + path("glint.toml") + " --size 64 36 -o " + path("d.png")).status, 0);
    EXPECT_EQ(read_png(dir_ / "d.png").width, 64);
    EXPECT_EQ(run_glint("render -c " + path("missing.toml")).status, 2);
}

TEST_F(AppRender, RejectsBadOptionsWithAMessage) {
    const std::string out = " -o " + path("x.png");
    for (const char* bad : {"--gbuffer-scale 0", "--gbuffer-scale 2", "--interlace 0", "--bounces -1",
                            "--animate sideways", "--isa sse9", "--size 0 10", "--frames 0",
                            "--bogus", "--vp 1 2"}) {
        const auto r = run_glint(std::string("render default ") + bad + out);
        EXPECT_EQ(r.status, 2) << bad << ": " << r.output;
        EXPECT_FALSE(r.output.empty()) << bad;
    }
    EXPECT_EQ(run_glint("render default -o " + path("frame%s.png")).status, 1);
    EXPECT_EQ(run_glint("render no-such-scene.ply" + out).status, 1);
    EXPECT_EQ(run_glint("render default --vp 0 1 0 --vi 0 1 0" + out).status, 1);
    EXPECT_FALSE(std::filesystem::exists(dir_ / "x.png"));
    EXPECT_EQ(run_glint("render default -o /no/such/folder/x.png --size 32 18").status, 1);
}

TEST_F(AppRender, ViewWithoutADisplaySuggestsRender) {
    EXPECT_EQ(run_glint("view --help").status, 0);
    const auto r = testing::run_glint_wrapped("env -u DISPLAY", "view default --frames 1");
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_NE(r.output.find("glint render"), std::string::npos) << r.output;
}

TEST_F(AppRender, ViewRunsABoundedNumberOfFramesUnderXvfb) {
    ASSERT_EQ(std::system("command -v xvfb-run >/dev/null 2>&1"), 0)
        << "xvfb-run is missing: scripts/setup installs the xvfb package";
    const auto r = testing::run_glint_wrapped(
        "xvfb-run -a -s '-screen 0 640x480x24'",
        "view default --frames 5 --size 320 180 --animate orbit --threads 1");
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("llvmpipe"), std::string::npos) << r.output;  // it drew with GL
}

}  // namespace
}  // namespace glint
