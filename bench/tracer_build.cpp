#include "tracer_build.h"

#include <dlfcn.h>

#include <stdexcept>

namespace glint::bench {
namespace {

// The Itanium C++ ABI's names of the functions called across (nm -D on the object).
constexpr const char* kTraceSymbol =
    "_ZN5glint11trace_dacrtERKNS_9FlatSceneESt4spanIKNS_3RayELm18446744073709551615EES3_"
    "INS_3HitELm18446744073709551615EERKNS_12DacrtOptionsERNS_14DacrtWorkspaceE";
constexpr const char* kWorkspaceConstructor = "_ZN5glint14DacrtWorkspaceC1Ev";
constexpr const char* kWorkspaceDestructor = "_ZN5glint14DacrtWorkspaceD1Ev";

void* symbol(void* handle, const char* name, const std::string& path) {
    void* address = dlsym(handle, name);
    if (!address) throw std::runtime_error(path + ": no " + name + " (not a Glint core build?)");
    return address;
}

}  // namespace

TracerBuild::TracerBuild(const std::string& path) : path_(path) {
    // This program has a core of its own linked in; the object's -Bsymbolic binds its calls
    // to its own definitions, and RTLD_LOCAL keeps them from later objects.
    handle_ = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle_) throw std::runtime_error(dlerror());
    try {
        trace_ = reinterpret_cast<TraceFunction>(symbol(handle_, kTraceSymbol, path));
        const auto construct =
            reinterpret_cast<WorkspaceFunction>(symbol(handle_, kWorkspaceConstructor, path));
        destroy_workspace_ =
            reinterpret_cast<WorkspaceFunction>(symbol(handle_, kWorkspaceDestructor, path));
        construct(workspace_);
    } catch (...) {
        dlclose(handle_);
        throw;
    }
}

TracerBuild::~TracerBuild() {
    destroy_workspace_(workspace_);
    dlclose(handle_);
}

DacrtStats TracerBuild::trace(const FlatScene& scene, std::span<const Ray> rays,
                              std::span<Hit> hits, const DacrtOptions& options) {
    return trace_(scene, rays, hits, options, *reinterpret_cast<DacrtWorkspace*>(workspace_));
}

}  // namespace glint::bench
