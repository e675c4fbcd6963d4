#pragma once
// What the glint subcommands share: option helpers and the error type that main turns into
// a message and an exit status.

#include <CLI/CLI.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "glint/scene.h"

namespace glint::app {

/// A user error found after parsing (bad combination of values, empty input...): exit 1.
class UsageError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// The --scene option every command takes: a built-in name or a model file.
CLI::Option* add_scene_option(CLI::App& cmd, std::string& scene);

/// Camera flags as Embree's tutorials spell them; unset ones keep the scene's camera.
struct CameraFlags {
    std::vector<float> vp, vi, vu;
    std::vector<int> size;
    float fov = 0;
    CLI::Option *vp_opt = nullptr, *vi_opt = nullptr, *vu_opt = nullptr, *size_opt = nullptr,
                *fov_opt = nullptr;

    void add_to(CLI::App& cmd);
    /// The scene's camera with the given flags applied; throws UsageError on a bad camera.
    Camera apply(Camera camera) const;
};

}  // namespace glint::app
