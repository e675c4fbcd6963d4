#pragma once
// A headless OpenGL 4.5 core context through EGL, with no surface and no display server:
// Mesa's surfaceless platform (EGL_MESA_platform_surfaceless, llvmpipe where there is no
// GPU), else the EGL device platform (EGL_EXT_platform_device, as NVIDIA's driver offers).

#include "glint/render/gl_context.h"

namespace glint::render {

class EglContext final : public GlContext {
public:
    /// Creates the context and makes it current. Throws GlError saying which step failed.
    EglContext();
    ~EglContext() override;
    EglContext(const EglContext&) = delete;
    EglContext& operator=(const EglContext&) = delete;

    void make_current() override;
    void present() override {}
    int drawable_width() const override { return 0; }
    int drawable_height() const override { return 0; }

    /// "surfaceless" or "device".
    const char* platform() const { return platform_; }

private:
    void* display_ = nullptr;  // EGLDisplay
    void* context_ = nullptr;  // EGLContext
    const char* platform_ = "";
};

}  // namespace glint::render
