// glint view: the full pipeline in a window, on a moving scene, with an overlay.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "camera_controller.h"
#include "commands.h"
#include "frame_flags.h"
#include "glint/builtin_scenes.h"
#include "glint/isa.h"
#include "glint/render/gl.h"
#include "glint/render/glfw_window.h"
#include "glint/render/renderer.h"
#include "overlay.h"

namespace glint::app {

namespace {

struct ViewArgs {
    FrameFlags frame;
    int frames = 0;  // 0: until the window closes
};

// What the keys change; the key callback reaches it through the window's user pointer.
struct ViewState {
    render::RenderOptions options;
    CameraController* controller = nullptr;
    bool paused = false, overlay = true, screenshot = false, options_changed = false;
};

void on_key(GLFWwindow* window, int key, int, int action, int) {
    if (action != GLFW_PRESS) return;
    auto& s = *static_cast<ViewState*>(glfwGetWindowUserPointer(window));
    render::RenderOptions& o = s.options;
    switch (key) {
        case GLFW_KEY_ESCAPE: glfwSetWindowShouldClose(window, GLFW_TRUE); return;
        case GLFW_KEY_P: o.use_pbo = !o.use_pbo; break;
        case GLFW_KEY_I: o.interlace = o.interlace >= 4 ? 1 : o.interlace * 2; break;
        case GLFW_KEY_G:
            o.gbuffer_scale = o.gbuffer_scale > 0.75f ? 0.5f : (o.gbuffer_scale > 0.375f ? 0.25f : 1.0f);
            break;
        case GLFW_KEY_B: o.bounces = (o.bounces + 1) % 4; break;
        case GLFW_KEY_SPACE: s.paused = !s.paused; return;
        case GLFW_KEY_H: s.overlay = !s.overlay; return;
        case GLFW_KEY_F2: s.screenshot = true; return;
        case GLFW_KEY_C: std::cout << "glint view " << s.controller->as_flags() << std::endl; return;
        case GLFW_KEY_EQUAL: case GLFW_KEY_KP_ADD: s.controller->faster(); return;
        case GLFW_KEY_MINUS: case GLFW_KEY_KP_SUBTRACT: s.controller->slower(); return;
        default: return;
    }
    s.options_changed = true;
}

int run_view(const ViewArgs& args) {
    if (!render::GlfwWindow::display_available()) {
        throw UsageError("no display (DISPLAY is not set): glint view needs a window. "
                         "Use `glint render` to render headless into PNG files.");
    }
    const auto limit = args.frame.thread_limit();
    const std::size_t threads =
        tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism);
    ViewState state;
    state.options = args.frame.render_options();
    const Scene base = load_scene(args.frame.scene);
    CameraController controller(args.frame.camera.apply(base.camera));
    state.controller = &controller;

    render::GlfwWindow window({controller.camera().width, controller.camera().height,
                               "Glint: " + base.name, false});
    glfwSetWindowUserPointer(window.handle(), &state);
    glfwSetKeyCallback(window.handle(), on_key);  // before ImGui, which chains to it
    Overlay overlay(window.handle());
    render::Renderer renderer(state.options);
    std::cerr << "glint view: " << base.name << ", " << base.triangle_count() << " triangles, "
              << window.description() << "; keys are listed in the overlay\n";

    using Clock = std::chrono::steady_clock;
    Clock::time_point last = Clock::now();
    double scene_seconds = args.frame.seconds(0), fps = 0;
    int screenshots = 0;
    Scene scene;
    for (int frame = 0; !window.should_close() && (args.frames == 0 || frame < args.frames); ++frame) {
        window.poll_events();
        const Clock::time_point now = Clock::now();
        const double dt = std::chrono::duration<double>(now - last).count();
        last = now;
        fps = fps == 0 ? 1.0 / std::max(dt, 1e-6) : 0.9 * fps + 0.1 / std::max(dt, 1e-6);
        if (!state.paused) scene_seconds += dt;

        controller.update(window.handle(), dt, !overlay.wants_mouse(), !overlay.wants_keyboard());
        const int width = window.drawable_width(), height = window.drawable_height();
        if (width <= 0 || height <= 0) continue;  // minimised
        controller.set_size(width, height);
        if (state.options_changed) {
            renderer.set_options(state.options);
            state.options_changed = false;
        }
        animate(base, args.frame.animation(), scene_seconds, scene);
        renderer.render(scene, controller.camera());

        glBlitNamedFramebuffer(renderer.output_framebuffer(), 0, 0, 0, width, height, 0, 0, width,
                               height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
        if (state.screenshot) {
            char name[64];
            std::snprintf(name, sizeof name, "glint-screenshot-%03d.png", screenshots++);
            write_png(name, renderer.read_image());
            std::cout << "wrote " << name << std::endl;
            state.screenshot = false;
        }
        if (state.overlay) {
            glBindFramebuffer(GL_FRAMEBUFFER, 0);
            glViewport(0, 0, width, height);
            overlay.draw({&renderer.timings(), &renderer.options(), fps, threads,
                          std::string(to_string(resolve_isa(state.options.tracer.isa))), base.name,
                          std::string(to_string(args.frame.animation())), state.paused});
        }
        window.present();
    }
    return 0;
}

}  // namespace

Command add_view_command(CLI::App& app) {
    auto* cmd = app.add_subcommand("view", "Open a window and run the full pipeline on a (moving) scene");
    auto args = std::make_shared<ViewArgs>();
    args->frame.add_to(*cmd);
    cmd->add_option("--frames", args->frames, "close the window after this many frames (0 = never)")
        ->check(CLI::Range(0, 100000000));
    return {cmd, [args] { return run_view(*args); }};
}

}  // namespace glint::app
