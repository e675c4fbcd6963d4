#include "glint/render/glfw_window.h"

#include <cstdlib>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "glint/render/gl_error.h"

namespace glint::render {

namespace {

// GLFW reports errors through a callback; the last one becomes the text of the exception.
thread_local std::string last_glfw_error;

void record_glfw_error(int, const char* description) { last_glfw_error = description; }

}  // namespace

bool GlfwWindow::display_available() {
    const char* display = std::getenv("DISPLAY");
    return display && *display;
}

GlfwWindow::GlfwWindow(const Options& options) {
    glfwSetErrorCallback(record_glfw_error);
    last_glfw_error.clear();
    if (!glfwInit()) throw GlError("cannot open a window: " + last_glfw_error);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 5);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    window_ = glfwCreateWindow(options.width, options.height, options.title.c_str(), nullptr, nullptr);
    if (!window_) {
        glfwTerminate();
        throw GlError("cannot open a window with OpenGL 4.5 core: " + last_glfw_error);
    }
    make_current();
    glfwSwapInterval(options.vsync ? 1 : 0);
}

GlfwWindow::~GlfwWindow() {
    glfwDestroyWindow(window_);
    glfwTerminate();
}

void GlfwWindow::make_current() { glfwMakeContextCurrent(window_); }
void GlfwWindow::present() { glfwSwapBuffers(window_); }

int GlfwWindow::drawable_width() const {
    int w = 0, h = 0;
    glfwGetFramebufferSize(window_, &w, &h);
    return w;
}

int GlfwWindow::drawable_height() const {
    int w = 0, h = 0;
    glfwGetFramebufferSize(window_, &w, &h);
    return h;
}

bool GlfwWindow::should_close() const { return glfwWindowShouldClose(window_) != 0; }
void GlfwWindow::request_close() { glfwSetWindowShouldClose(window_, GLFW_TRUE); }
void GlfwWindow::poll_events() { glfwPollEvents(); }

}  // namespace glint::render
