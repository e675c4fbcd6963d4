#pragma once
// The viewer's camera: left-drag orbits around the look-at point, right-drag looks around,
// W A S D move, Q E go down and up, Shift moves faster; +/- change the speed.

#include <string>

#include "glint/scene.h"

struct GLFWwindow;

namespace glint::app {

class CameraController {
public:
    explicit CameraController(const Camera& start) : camera_(start) {}

    /// Applies the keys held and the mouse moved since the last call; `mouse_free` and
    /// `keys_free` are false while the overlay uses them.
    void update(GLFWwindow* window, double seconds, bool mouse_free, bool keys_free);
    void faster() { speed_ *= 1.5f; }
    void slower() { speed_ /= 1.5f; }
    float speed() const { return speed_; }

    const Camera& camera() const { return camera_; }
    void set_size(int width, int height) {
        camera_.width = width;
        camera_.height = height;
    }
    /// The camera as glint flags: "--vp x y z --vi x y z --vu x y z --fov f".
    std::string as_flags() const;

private:
    Camera camera_;
    float speed_ = 2.0f;  // units per second
    double last_x_ = 0, last_y_ = 0;
    bool dragging_ = false;
};

}  // namespace glint::app
