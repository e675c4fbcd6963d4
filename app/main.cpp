// glint: the command-line front end. Only this layer prints errors and chooses exit codes.
//   0 success, 1 a runtime error (bad file, bad scene...), 2 a command-line error.

#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

#include "cli_common.h"
#include "commands.h"

int main(int argc, char** argv) {
    CLI::App app{"Glint: ray-traced reflections by divide-and-conquer ray tracing", "glint"};
    app.require_subcommand(1);
    app.set_version_flag("--version", "glint 0.1.0");
    // -c FILE works before or after the command (fallthrough); the file's [render] or [view]
    // section holds that command's options, as name = value lines (TOML).
    app.set_config("-c,--config", "", "read options from a TOML file: a [render] or [view] section of name = value lines");
    app.fallthrough();
    const glint::app::Command commands[] = {
        glint::app::add_view_command(app),
        glint::app::add_render_command(app),
        glint::app::add_trace_command(app),
        glint::app::add_rays_command(app),
        glint::app::add_hash_command(app),
    };
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        const int code = app.exit(e);
        return code == 0 ? 0 : 2;
    }
    try {
        for (const glint::app::Command& command : commands) {
            if (command.cli->parsed()) return command.run();
        }
        std::cerr << "glint: no command given\n";
        return 2;
    } catch (const std::exception& e) {
        std::cerr << "glint: error: " << e.what() << '\n';
        return 1;
    }
}
