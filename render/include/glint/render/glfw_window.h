#pragma once
// A window with an OpenGL 4.5 core context (GLFW 3.3, which needs an X display).

#include <string>

#include "glint/render/gl_context.h"

struct GLFWwindow;

namespace glint::render {

class GlfwWindow final : public GlContext {
public:
    struct Options {
        int width = 1280, height = 720;
        std::string title = "Glint";
        bool vsync = false;  // off: frame times show the pipeline, not the display
    };

    /// Opens the window and makes its context current. Throws GlError with GLFW's reason
    /// (for example that no display is available).
    explicit GlfwWindow(const Options& options);
    ~GlfwWindow() override;
    GlfwWindow(const GlfwWindow&) = delete;
    GlfwWindow& operator=(const GlfwWindow&) = delete;

    void make_current() override;
    void present() override;
    int drawable_width() const override;
    int drawable_height() const override;

    GLFWwindow* handle() const { return window_; }
    bool should_close() const;
    void request_close();
    void poll_events();

    /// Whether an X display is named by the environment (GLFW 3.3 cannot open a window
    /// without one).
    static bool display_available();

private:
    GLFWwindow* window_ = nullptr;
};

}  // namespace glint::render
