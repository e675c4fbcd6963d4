#pragma once
// A build of Glint's tracer loaded from its own core library as a shared object
// (scripts/ab-builds makes one for any commit), so that two builds can trace in one process
// (glint_ab, paired_builds.cpp). Its symbols stay its own: it is loaded with RTLD_LOCAL and
// linked with -Bsymbolic. Only trace_dacrt and DacrtWorkspace's constructor and destructor
// are called across, so the caller's FlatScene, Ray, Hit, DacrtOptions and DacrtWorkspace
// must be laid out as the build's are; glint_ab checks every case's hits against its own
// tracer's, which a build laid out otherwise would not give.

#include <span>
#include <string>

#include "glint/dacrt.h"

namespace glint::bench {

class TracerBuild {
public:
    /// Loads the shared object at `path`; throws std::runtime_error saying what failed.
    explicit TracerBuild(const std::string& path);
    ~TracerBuild();
    TracerBuild(const TracerBuild&) = delete;
    TracerBuild& operator=(const TracerBuild&) = delete;

    /// The build's trace_dacrt, with a workspace of its own kept across calls.
    DacrtStats trace(const FlatScene& scene, std::span<const Ray> rays, std::span<Hit> hits,
                     const DacrtOptions& options);

    const std::string& path() const { return path_; }

private:
    using TraceFunction = DacrtStats (*)(const FlatScene&, std::span<const Ray>,
                                         std::span<Hit>, const DacrtOptions&, DacrtWorkspace&);
    using WorkspaceFunction = void (*)(void*);

    std::string path_;
    void* handle_ = nullptr;
    TraceFunction trace_ = nullptr;
    WorkspaceFunction destroy_workspace_ = nullptr;
    // Constructed by the build's own constructor, so that its buffers are its own.
    alignas(DacrtWorkspace) unsigned char workspace_[sizeof(DacrtWorkspace)];
};

}  // namespace glint::bench
