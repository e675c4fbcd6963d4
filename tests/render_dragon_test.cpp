// The GL frame of dragon-room:4 against the CPU reference, and its golden frame.

#include <gtest/gtest.h>

#include "gl_test_support.h"
#include "glint/builtin_scenes.h"
#include "glint/reference_renderer.h"
#include "glint/render/renderer.h"

namespace glint {
namespace {

Image gl_frame(const Scene& scene, const Camera& camera, int bounces) {
    testing::gl_context();
    render::RenderOptions options;
    options.use_pbo = false;
    options.bounces = bounces;
    render::Renderer renderer(options);
    renderer.render(scene, camera);
    return renderer.read_image();
}

TEST(RenderReferenceDragon, DragonRoomMatchesTheCpuReference) {
    const Scene scene = load_scene("dragon-room:4");
    Camera camera = scene.camera;
    camera.width = 640;
    camera.height = 360;
    for (int bounces : {1, 2}) {
        ReferenceOptions ro;
        ro.bounces = bounces;
        const ReferenceFrame reference = render_reference(scene, camera, ro);
        const std::string name = "dragon-room-4-" + std::to_string(bounces) + "-bounces";
        EXPECT_TRUE(testing::images_match(name, gl_frame(scene, camera, bounces), reference.image,
                                          2, 0.99, reference.silhouette));
    }
}

TEST(GoldenImagesDragon, DragonRoomMatchesItsGoldenFrame) {
    const Scene scene = load_scene("dragon-room:4");
    Camera camera = scene.camera;
    camera.width = 160;
    camera.height = 90;
    testing::expect_matches_golden(gl_frame(scene, camera, 1), "dragon-room-4-160x90.png");
}

}  // namespace
}  // namespace glint
