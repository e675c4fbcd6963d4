#pragma once
// The options `glint render` and `glint view` share, spelled as in Embree's tutorials, and
// what they turn into: a scene, a camera, renderer options, a thread limit, an animation.

#include <CLI/CLI.hpp>
#include <cstdint>
#include <memory>
#include <string>

#include <tbb/global_control.h>

#include "cli_common.h"
#include "glint/animation.h"
#include "glint/render/renderer.h"
#include "glint/scene.h"

namespace glint::app {

struct FrameFlags {
    std::string scene = "default";
    CameraFlags camera;
    int threads = 0;
    float gbuffer_scale = 1.0f;
    int interlace = 1;
    int bounces = 1;
    bool no_pbo = false;
    std::string isa = "auto";
    std::uint64_t seed = 0;
    std::string animate = "none";
    double fps = 30;

    /// Registers the flags and a positional SCENE on `cmd`.
    void add_to(CLI::App& cmd);
    /// Throws UsageError for values CLI11 cannot check alone.
    render::RenderOptions render_options() const;
    Animation animation() const;
    /// Animation time of frame k: k / fps, shifted by a start time drawn from --seed.
    double seconds(std::uint64_t frame) const;
    /// The --threads limit for the whole command (null when 0: all cores).
    std::unique_ptr<tbb::global_control> thread_limit() const;
};

}  // namespace glint::app
