#pragma once
// Each subcommand registers its options on the app and returns the function that runs it.

#include <CLI/CLI.hpp>
#include <functional>

namespace glint::app {

/// A registered subcommand and the function that runs it once parsing has chosen it.
struct Command {
    CLI::App* cli = nullptr;
    std::function<int()> run;
};

Command add_trace_command(CLI::App& app);
Command add_rays_command(CLI::App& app);
Command add_hash_command(CLI::App& app);
Command add_render_command(CLI::App& app);
Command add_view_command(CLI::App& app);

}  // namespace glint::app
