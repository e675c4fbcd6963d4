#pragma once
// The viewer's overlay (Dear ImGui, Debian's libimgui-dev with its GLFW and OpenGL 3
// backends): fps, stage times, rays per frame, Mrays/s, threads, ISA and the keys.

#include <string>

#include "glint/render/renderer.h"

struct GLFWwindow;

namespace glint::app {

struct OverlayInfo {
    const render::FrameTimings* timings = nullptr;
    const render::RenderOptions* options = nullptr;
    double fps = 0;
    std::size_t threads = 0;
    std::string isa, scene, animation;
    bool paused = false;
};

class Overlay {
public:
    /// Installs ImGui on the window (its callbacks chain to those set before).
    explicit Overlay(GLFWwindow* window);
    ~Overlay();
    Overlay(const Overlay&) = delete;
    Overlay& operator=(const Overlay&) = delete;

    /// Draws into the default framebuffer of the current context.
    void draw(const OverlayInfo& info);
    bool wants_mouse() const;
    bool wants_keyboard() const;
};

}  // namespace glint::app
