// The GL frame under headless EGL (llvmpipe here), stage by stage and against the CPU
// reference renderer.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "gl_test_support.h"
#include "glint/builtin_scenes.h"
#include "glint/camera_matrices.h"
#include "glint/camera_rays.h"
#include "glint/half.h"
#include "glint/oracle.h"
#include "glint/reference_renderer.h"
#include "glint/render/gbuffer.h"
#include "glint/render/gl_error.h"
#include "glint/render/renderer.h"
#include "glint/render/shader_program.h"
#include "glint/shading.h"
#include "test_support.h"

namespace glint {
namespace {

using render::RenderOptions;
using render::Renderer;

Camera sized(const Scene& scene, int width, int height) {
    Camera c = scene.camera;
    c.width = width;
    c.height = height;
    return c;
}

RenderOptions blocking(int bounces = 1) {
    RenderOptions o;
    o.use_pbo = false;
    o.bounces = bounces;
    return o;
}

RenderOptions with_pbo() {
    RenderOptions o = blocking();
    o.use_pbo = true;
    return o;
}

::testing::AssertionResult same_records(const DrawRayBatch& a, const DrawRayBatch& b) {
    if (a.records.size() != b.records.size()) {
        return ::testing::AssertionFailure() << a.records.size() << " records against " << b.records.size();
    }
    if (std::memcmp(a.records.data(), b.records.data(), a.records.size() * sizeof(DrawRay)) != 0) {
        return ::testing::AssertionFailure() << "the records differ";
    }
    return ::testing::AssertionSuccess();
}

Image render_frame(const Scene& scene, const Camera& camera, const RenderOptions& options) {
    testing::gl_context();
    Renderer renderer(options);
    renderer.render(scene, camera);
    return renderer.read_image();
}

void expect_matches_reference(const std::string& name, const Scene& scene, const Camera& camera,
                              int bounces) {
    const Image gl = render_frame(scene, camera, blocking(bounces));
    ReferenceOptions ro;
    ro.bounces = bounces;
    const ReferenceFrame reference = render_reference(scene, camera, ro);
    // The stated tolerance: 99% of the pixels off silhouettes within 2/255 per channel.
    EXPECT_TRUE(testing::images_match(name, gl, reference.image, 2, 0.99, reference.silhouette));
    // And over the whole frame, silhouettes included, most pixels still agree.
    EXPECT_TRUE(testing::images_match(name + "-all", gl, reference.image, 2, 0.97));
}

TEST(RenderReference, DefaultSceneMatchesTheCpuReference) {
    const Scene scene = make_default_scene();
    expect_matches_reference("default", scene, sized(scene, 640, 360), 1);
}

TEST(RenderReference, WithoutReflectionsMatchesTheCpuReference) {
    const Scene scene = make_default_scene();
    expect_matches_reference("default-0-bounces", scene, sized(scene, 320, 180), 0);
}

TEST(RenderBounces, TwoBouncesShowTheKnotInsideItsOwnReflection) {
    const Scene scene = make_default_scene();
    const Camera camera = sized(scene, 640, 360);
    expect_matches_reference("default-2-bounces", scene, camera, 2);

    testing::gl_context();
    Renderer renderer(blocking(2));
    renderer.render(scene, camera);
    const Image two = renderer.read_image();
    // Second-bounce rays start on the knot where the first bounce hit the knot itself.
    const DrawRayBatch& second = renderer.draw_rays(1);
    ASSERT_GT(second.records.size(), 100u);
    const Image one = render_frame(scene, camera, blocking(1));
    const ImageComparison c = compare_images(two, one, 2);
    EXPECT_GT(c.compared - c.within, 500u) << "the second bounce changed too few pixels";
}

TEST(GBuffer, HoldsViewSpaceNormalsPositionsAndTheReflectivityBit) {
    const Scene scene = make_default_scene();
    const Camera camera = sized(scene, 320, 180);
    testing::gl_context();
    Renderer renderer(blocking());
    renderer.render(scene, camera);
    ASSERT_EQ(renderer.gbuffer_width(), 320);
    const auto normals = renderer.read_gbuffer_channel(render::kNormalChannel);
    const auto positions = renderer.read_gbuffer_channel(render::kPositionChannel);

    const FlatScene flat = testing::flat_of(scene);
    const std::vector<Ray> rays = camera_rays(camera);  // top row first
    std::vector<Hit> hits(rays.size());
    trace_oracle(flat, rays, hits);
    ReferenceOptions no_bounces;
    no_bounces.bounces = 0;
    const ReferenceFrame reference = render_reference(scene, camera, no_bounces);
    const CameraBasis b = make_camera_basis(camera);
    const auto to_view = [&](Vec3 w) {  // a world direction in view space
        return Vec3{dot(w, b.right), dot(w, b.up), -dot(w, b.forward)};
    };
    std::size_t checked = 0, reflective = 0;
    for (std::size_t i = 0; i < rays.size(); i += 7) {
        if (reference.silhouette[i] || !hits[i].is_hit()) continue;
        const std::size_t x = i % 320, y = 179 - i / 320;  // GL rows run bottom-up
        const std::size_t g = y * 320 + x;
        const FullTriangle tri = flat.full(hits[i].prim);
        const Vec3 n = to_view(face_toward(hit_normal(tri, hits[i]), rays[i].direction));
        for (int a = 0; a < 3; ++a) {
            EXPECT_NEAR(normals[4 * g + a] / 65535.0f * 2 - 1, n[a], 0.02f) << "pixel " << i;
        }
        const bool is_reflective = flat.materials[tri.material].reflectivity > 0;
        EXPECT_EQ(normals[4 * g + 3], is_reflective ? 65535 : 0) << "pixel " << i;
        const Vec3 p = to_view(hit_position(tri, hits[i]) - camera.eye);
        for (int a = 0; a < 3; ++a) {
            EXPECT_NEAR(half_to_float(positions[3 * g + a]), p[a], 0.01f * std::fabs(p.z))
                << "pixel " << i;
        }
        ++checked;
        reflective += is_reflective;
    }
    EXPECT_GT(checked, 5000u);
    EXPECT_GT(reflective, 300u);
}

TEST(Readback, PixelBuffersGiveTheBlockingFrameOnAStillScene) {
    const Scene scene = make_default_scene();
    const Camera camera = sized(scene, 320, 180);
    testing::gl_context();
    Renderer pbo(with_pbo()), without(blocking());
    for (int frame = 0; frame < 3; ++frame) {
        pbo.render(scene, camera);
        without.render(scene, camera);
        EXPECT_EQ(pbo.read_image().rgb, without.read_image().rgb) << "frame " << frame;
        EXPECT_TRUE(same_records(pbo.draw_rays(0), without.draw_rays(0))) << "frame " << frame;
    }
}

TEST(Readback, PixelBuffersTraceThePreviousFramesGBuffer) {
    const Scene scene = make_default_scene();
    Camera first = sized(scene, 320, 180), second = first;
    second.eye = {first.eye.x + 0.7f, first.eye.y - 0.3f, first.eye.z};
    testing::gl_context();
    Renderer pbo(with_pbo()), without(blocking());
    pbo.render(scene, first);   // the first frame waits for its own G-buffer
    pbo.render(scene, second);  // traces the first camera's G-buffer
    without.render(scene, first);
    EXPECT_TRUE(same_records(pbo.draw_rays(0), without.draw_rays(0)));
}

TEST(Readback, TurningReflectionsBackOnNeverTracesAnOldGBuffer) {
    const Scene scene = make_default_scene();
    Camera first = sized(scene, 320, 180), second = first;
    second.eye = {first.eye.x + 0.7f, first.eye.y - 0.3f, first.eye.z};
    testing::gl_context();
    Renderer pbo(with_pbo()), without(blocking());
    pbo.render(scene, first);
    RenderOptions off = with_pbo();
    off.bounces = 0;
    pbo.set_options(off);
    pbo.render(scene, second);
    pbo.set_options(with_pbo());
    pbo.render(scene, second);  // must wait for its own G-buffer, not trace the first camera's
    without.render(scene, second);
    EXPECT_TRUE(same_records(pbo.draw_rays(0), without.draw_rays(0)));
}

TEST(Interlace, EveryPixelIsTracedOnceInNFrames) {
    const Scene scene = make_default_scene();
    const Camera camera = sized(scene, 320, 180);
    testing::gl_context();
    Renderer full(blocking());
    full.render(scene, camera);
    const Image expected = full.read_image();
    const std::size_t all_rays = full.timings().reflection_rays;

    RenderOptions o = blocking();
    o.interlace = 3;
    Renderer interlaced(o);
    std::size_t traced = 0;
    for (int frame = 0; frame < 3; ++frame) {
        interlaced.render(scene, camera);
        traced += interlaced.timings().reflection_rays;
        EXPECT_LT(interlaced.timings().reflection_rays, all_rays / 3 + 200);
        if (frame < 2) {
            EXPECT_NE(interlaced.read_image().rgb, expected.rgb) << "frame " << frame;
        }
    }
    EXPECT_EQ(traced, all_rays);
    // After n frames of a still scene every R-buffer pixel has been drawn once.
    EXPECT_EQ(interlaced.read_image().rgb, expected.rgb);
}

TEST(MixedResolution, HalfSizeGBufferStillMatchesTheReference) {
    const Scene scene = make_default_scene();
    const Camera camera = sized(scene, 640, 360);
    testing::gl_context();
    RenderOptions o = blocking();
    o.gbuffer_scale = 0.5f;
    Renderer renderer(o);
    renderer.render(scene, camera);
    EXPECT_EQ(renderer.gbuffer_width(), 320);
    EXPECT_EQ(renderer.gbuffer_height(), 180);
    EXPECT_EQ(renderer.read_rbuffer(0).width, 320);
    const ReferenceFrame reference = render_reference(scene, camera);
    Renderer full(blocking());
    full.render(scene, camera);
    EXPECT_LT(renderer.timings().reflection_rays, full.timings().reflection_rays / 3);
    // Reflections at a quarter of the samples: blurrier, so a looser tolerance.
    EXPECT_TRUE(testing::images_match("default-half-gbuffer", renderer.read_image(),
                                      reference.image, 16, 0.95, reference.silhouette));
}

TEST(Timings, EveryStageIsMeasured) {
    const Scene scene = make_default_scene();
    testing::gl_context();
    Renderer renderer;  // PBO readback, one bounce: the defaults
    for (std::uint64_t frame = 0; frame < 2; ++frame) {
        renderer.render(scene, sized(scene, 160, 90));
        const render::FrameTimings& t = renderer.timings();
        EXPECT_EQ(t.frame, frame);
        for (std::size_t s = 0; s < render::kStageCount; ++s) {
            EXPECT_GE(t.cpu_ms[s], 0.0) << render::stage_name(static_cast<render::Stage>(s));
        }
        for (render::Stage s : {render::Stage::gbuffer, render::Stage::readback,
                                render::Stage::rbuffer, render::Stage::final_pass}) {
            EXPECT_GE(t.gpu_ms[static_cast<std::size_t>(s)], 0.0) << render::stage_name(s);
        }
        EXPECT_EQ(t.gpu_ms[static_cast<std::size_t>(render::Stage::trace)], -1.0);
        EXPECT_GT(t.reflection_rays, 0u);
        EXPECT_GE(t.frame_ms, t.cpu_ms[static_cast<std::size_t>(render::Stage::trace)]);
    }
}

TEST(RenderOptionsCheck, RejectsValuesOutOfRange) {
    const auto rejects = [](auto change) {
        RenderOptions o;
        change(o);
        EXPECT_THROW(render::validate(o), std::invalid_argument);
    };
    rejects([](RenderOptions& o) { o.gbuffer_scale = 0.05f; });
    rejects([](RenderOptions& o) { o.gbuffer_scale = 1.5f; });
    rejects([](RenderOptions& o) { o.gbuffer_scale = NAN; });
    rejects([](RenderOptions& o) { o.interlace = 0; });
    rejects([](RenderOptions& o) { o.bounces = -1; });
    EXPECT_NO_THROW(render::validate(RenderOptions{}));
}

TEST(GlErrors, ShaderFailuresCarryTheProgramNameAndTheLog) {
    testing::gl_context();
    try {
        render::ShaderProgram broken("broken-test-program",
                                     {{GL_FRAGMENT_SHADER, {"\nvoid main() { undefined_call(); }"}}});
        FAIL() << "a broken shader compiled";
    } catch (const render::GlError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("broken-test-program"), std::string::npos) << what;
        EXPECT_NE(what.find("undefined_call"), std::string::npos) << what;  // the driver's log
    }
    EXPECT_THROW(render::ShaderProgram("missing", {{GL_VERTEX_SHADER, {"no-such-file.vert"}}}),
                 render::GlError);
}

TEST(GlErrors, IncompleteFramebuffersAreNamed) {
    testing::gl_context();
    const render::Framebuffer empty = render::Framebuffer::create();
    try {
        render::check_framebuffer(empty.id(), "empty-test-fbo");
        FAIL() << "an empty framebuffer passed";
    } catch (const render::GlError& e) {
        EXPECT_NE(std::string(e.what()).find("empty-test-fbo"), std::string::npos);
    }
}

TEST(GlObjects, AreMoveOnlyOwners) {
    testing::gl_context();
    GLuint name = 0;
    {
        render::Buffer a = render::Buffer::create();
        name = a.id();
        ASSERT_TRUE(glIsBuffer(name));
        render::Buffer b = std::move(a);
        EXPECT_FALSE(a);
        EXPECT_EQ(b.id(), name);
        static_assert(!std::is_copy_constructible_v<render::Buffer>);
    }
    EXPECT_FALSE(glIsBuffer(name));  // deleted with its owner
}

// Golden frames: small images of the GL frame, checked in; GLINT_REFRESH_GOLDEN=1 rewrites
// them (scripts/refresh-golden).
TEST(GoldenImages, DefaultSceneMatchesItsGoldenFrame) {
    const Scene scene = make_default_scene();
    testing::expect_matches_golden(render_frame(scene, sized(scene, 160, 90), blocking()),
                                   "default-160x90.png");
}

}  // namespace
}  // namespace glint
