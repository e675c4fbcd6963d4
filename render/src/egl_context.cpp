#include "glint/render/egl_context.h"

#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#define EGL_EGLEXT_PROTOTYPES 1
#include <EGL/egl.h>
#include <EGL/eglext.h>

#include "glint/render/gl_error.h"

namespace glint::render {

namespace {

std::string egl_error(const char* step) {
    char code[16];
    std::snprintf(code, sizeof code, "0x%04X", static_cast<unsigned>(eglGetError()));
    return std::string("EGL: ") + step + " failed (error " + code + ")";
}

bool has_extension(const char* list, const char* name) {
    if (!list) return false;
    const std::size_t n = std::strlen(name);
    for (const char* p = std::strstr(list, name); p; p = std::strstr(p + n, name)) {
        if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
    }
    return false;
}

// The first display that initialises, trying the surfaceless platform, then each device.
EGLDisplay open_display(const char*& platform) {
    const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (has_extension(client, "EGL_MESA_platform_surfaceless")) {
        EGLDisplay d = eglGetPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
        if (d != EGL_NO_DISPLAY && eglInitialize(d, nullptr, nullptr)) {
            platform = "surfaceless";
            return d;
        }
    }
    if (has_extension(client, "EGL_EXT_platform_device")) {
        auto query_devices = reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(
            eglGetProcAddress("eglQueryDevicesEXT"));
        EGLint count = 0;
        if (query_devices && query_devices(0, nullptr, &count) && count > 0) {
            std::vector<EGLDeviceEXT> devices(static_cast<std::size_t>(count));
            query_devices(count, devices.data(), &count);
            for (EGLDeviceEXT device : devices) {
                EGLDisplay d = eglGetPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, device, nullptr);
                if (d != EGL_NO_DISPLAY && eglInitialize(d, nullptr, nullptr)) {
                    platform = "device";
                    return d;
                }
            }
        }
    }
    throw GlError(egl_error("no surfaceless or device display could be initialised;") +
                  " is Mesa's EGL driver (libegl-mesa0) installed?");
}

}  // namespace

EglContext::EglContext() {
    EGLDisplay display = open_display(platform_);
    display_ = display;
    try {
        if (!eglBindAPI(EGL_OPENGL_API)) throw GlError(egl_error("eglBindAPI(OpenGL)"));
        const char* extensions = eglQueryString(display, EGL_EXTENSIONS);
        if (!has_extension(extensions, "EGL_KHR_surfaceless_context")) {
            throw GlError("EGL: the display lacks EGL_KHR_surfaceless_context");
        }
        // A configless context where offered; otherwise any config that supports desktop GL.
        EGLConfig config = EGL_NO_CONFIG_KHR;
        if (!has_extension(extensions, "EGL_KHR_no_config_context") &&
            !has_extension(extensions, "EGL_MESA_configless_context")) {
            const EGLint wanted[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
            EGLint found = 0;
            if (!eglChooseConfig(display, wanted, &config, 1, &found) || found == 0) {
                throw GlError(egl_error("eglChooseConfig(OpenGL)"));
            }
        }
        const EGLint attributes[] = {EGL_CONTEXT_MAJOR_VERSION, 4, EGL_CONTEXT_MINOR_VERSION, 5,
                                     EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                     EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
        EGLContext context = eglCreateContext(display, config, EGL_NO_CONTEXT, attributes);
        if (context == EGL_NO_CONTEXT) throw GlError(egl_error("creating an OpenGL 4.5 core context"));
        context_ = context;
        make_current();
    } catch (...) {
        if (context_) eglDestroyContext(display, context_);
        eglTerminate(display);
        throw;
    }
}

EglContext::~EglContext() {
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(display_, context_);
    eglTerminate(display_);
}

void EglContext::make_current() {
    if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_)) {
        throw GlError(egl_error("eglMakeCurrent"));
    }
}

}  // namespace glint::render
