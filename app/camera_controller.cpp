#include "camera_controller.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

namespace glint::app {

namespace {

// v turned by `yaw` about the world's up axis and by `pitch` about the horizontal axis,
// with the pitch kept away from the poles.
Vec3 turn(Vec3 v, float yaw, float pitch) {
    const float r = length(v);
    float theta = std::atan2(v.x, v.z) + yaw;
    float phi = std::asin(std::clamp(v.y / r, -1.0f, 1.0f)) + pitch;
    phi = std::clamp(phi, -1.5f, 1.5f);
    return {r * std::cos(phi) * std::sin(theta), r * std::sin(phi), r * std::cos(phi) * std::cos(theta)};
}

}  // namespace

void CameraController::update(GLFWwindow* window, double seconds, bool mouse_free, bool keys_free) {
    double x = 0, y = 0;
    glfwGetCursorPos(window, &x, &y);
    const bool left = glfwGetMouseButton(window, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS;
    const bool right = glfwGetMouseButton(window, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS;
    if (mouse_free && (left || right)) {
        if (dragging_) {
            const auto dx = static_cast<float>(x - last_x_) * -0.005f;
            const auto dy = static_cast<float>(y - last_y_) * 0.005f;
            if (left) {  // orbit: the eye moves around the look-at point
                camera_.eye = camera_.target + turn(camera_.eye - camera_.target, dx, dy);
            } else {  // look: the look-at point moves around the eye
                camera_.target = camera_.eye + turn(camera_.target - camera_.eye, dx, -dy);
            }
        }
        dragging_ = true;
    } else {
        dragging_ = false;
    }
    last_x_ = x;
    last_y_ = y;

    if (!keys_free) return;
    const auto held = [&](int key) { return glfwGetKey(window, key) == GLFW_PRESS; };
    Vec3 forward = camera_.target - camera_.eye;
    forward.y = 0;
    forward = normalize(forward);
    const Vec3 right_dir = normalize(cross(forward, camera_.up));
    Vec3 move{};
    if (held(GLFW_KEY_W)) move = move + forward;
    if (held(GLFW_KEY_S)) move = move - forward;
    if (held(GLFW_KEY_D)) move = move + right_dir;
    if (held(GLFW_KEY_A)) move = move - right_dir;
    if (held(GLFW_KEY_E)) move = move + Vec3{0, 1, 0};
    if (held(GLFW_KEY_Q)) move = move - Vec3{0, 1, 0};
    const float boost = held(GLFW_KEY_LEFT_SHIFT) || held(GLFW_KEY_RIGHT_SHIFT) ? 4.0f : 1.0f;
    const Vec3 step = move * (speed_ * boost * static_cast<float>(seconds));
    camera_.eye = camera_.eye + step;
    camera_.target = camera_.target + step;
}

std::string CameraController::as_flags() const {
    char text[256];
    const Camera& c = camera_;
    std::snprintf(text, sizeof text, "--vp %g %g %g --vi %g %g %g --vu %g %g %g --fov %g", c.eye.x,
                  c.eye.y, c.eye.z, c.target.x, c.target.y, c.target.z, c.up.x, c.up.y, c.up.z,
                  c.fov_deg);
    return text;
}

}  // namespace glint::app
