#include "cli_common.h"

#include <cmath>

#include "glint/builtin_scenes.h"

namespace glint::app {

CLI::Option* add_scene_option(CLI::App& cmd, std::string& scene) {
    return cmd.add_option("--scene", scene, "built-in scene (" + builtin_scene_names() + ") or model file")
        ->required();
}

void CameraFlags::add_to(CLI::App& cmd) {
    vp_opt = cmd.add_option("--vp", vp, "camera position x y z")->expected(3);
    vi_opt = cmd.add_option("--vi", vi, "camera look-at point x y z")->expected(3);
    vu_opt = cmd.add_option("--vu", vu, "camera up vector x y z")->expected(3);
    size_opt = cmd.add_option("--size", size, "image width and height in pixels")
                   ->expected(2)
                   ->check(CLI::Range(1, 16384));
    fov_opt = cmd.add_option("--fov", fov, "vertical field of view in degrees")
                  ->check(CLI::Range(0.01f, 179.0f));
}

Camera CameraFlags::apply(Camera camera) const {
    if (*vp_opt) camera.eye = {vp[0], vp[1], vp[2]};
    if (*vi_opt) camera.target = {vi[0], vi[1], vi[2]};
    if (*vu_opt) camera.up = {vu[0], vu[1], vu[2]};
    if (*size_opt) {
        camera.width = size[0];
        camera.height = size[1];
    }
    if (*fov_opt) camera.fov_deg = fov;
    const Vec3 forward = camera.target - camera.eye;
    if (!is_finite(camera.eye) || !is_finite(camera.target) || !is_finite(camera.up)) {
        throw UsageError("camera vectors must be finite");
    }
    if (length(forward) == 0) throw UsageError("--vp and --vi must differ");
    if (length(cross(forward, camera.up)) == 0) {
        throw UsageError("--vu must not be parallel to the viewing direction");
    }
    return camera;
}

}  // namespace glint::app
