// glint render: frames through headless EGL into PNG files, with a progress line and optional
// per-frame stage timings.

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <regex>
#include <string>

#include <unistd.h>

#include "commands.h"
#include "frame_flags.h"
#include "frame_stats.h"
#include "glint/builtin_scenes.h"
#include "glint/isa.h"
#include "glint/render/egl_context.h"
#include "glint/render/renderer.h"

namespace glint::app {

namespace {

struct RenderArgs {
    FrameFlags frame;
    int frames = 1;
    std::string output = "glint.png";
    std::string stats;
};

// "frames/%04d.png" -> frames/0007.png; a name without a pattern gets the last frame only.
bool is_pattern(const std::string& name) { return name.find('%') != std::string::npos; }

std::string frame_path(const std::string& pattern, int frame) {
    char path[4096];
    std::snprintf(path, sizeof path, pattern.c_str(), frame);
    return path;
}

int run_render(const RenderArgs& args) {
    if (is_pattern(args.output) &&
        !std::regex_match(args.output, std::regex(R"([^%]*%0?[0-9]*d[^%]*)"))) {
        throw UsageError("-o " + args.output + ": a pattern takes one %d (such as %04d)");
    }
    const auto limit = args.frame.thread_limit();
    const render::RenderOptions options = args.frame.render_options();
    const Scene base = load_scene(args.frame.scene);
    const Camera camera = args.frame.camera.apply(base.camera);
    std::ofstream stats;
    if (!args.stats.empty()) {
        stats.open(args.stats);
        if (!stats) throw std::runtime_error("cannot write " + args.stats);
        stats << "[\n";
    }

    render::EglContext context;
    render::Renderer renderer(options);
    std::cerr << "glint render: " << base.name << ", " << base.triangle_count() << " triangles, "
              << camera.width << "x" << camera.height << ", " << context.description()
              << ", tracer isa " << to_string(resolve_isa(options.tracer.isa)) << '\n';
    Scene scene;
    std::string last_written;
    const bool terminal = isatty(STDERR_FILENO) != 0;
    for (int k = 0; k < args.frames; ++k) {
        animate(base, args.frame.animation(), args.frame.seconds(static_cast<std::uint64_t>(k)), scene);
        renderer.render(scene, camera);
        const render::FrameTimings& t = renderer.timings();
        if (is_pattern(args.output) || k + 1 == args.frames) {
            last_written = is_pattern(args.output) ? frame_path(args.output, k) : args.output;
            write_png(last_written, renderer.read_image());
        }
        if (stats) stats << "  " << timings_json(t) << (k + 1 < args.frames ? ",\n" : "\n");
        // One line rewritten in place on a terminal; a line per frame into a log.
        char line[160];
        std::snprintf(line, sizeof line, "%sframe %d/%d  %.1f ms  %zu reflection rays  %.2f Mrays/s%s",
                      terminal ? "\r" : "", k + 1, args.frames, t.frame_ms, t.reflection_rays,
                      trace_mrays_per_second(t), terminal ? "   " : "\n");
        std::cerr << line << std::flush;
    }
    if (terminal) std::cerr << '\n';
    if (stats) {
        stats << "]\n";
        stats.close();
        if (!stats) throw std::runtime_error("cannot write " + args.stats);
    }
    std::cout << "wrote " << (is_pattern(args.output) ? args.output + " (" + std::to_string(args.frames) + " frames)" : last_written)
              << '\n';
    return 0;
}

}  // namespace

Command add_render_command(CLI::App& app) {
    auto* cmd = app.add_subcommand(
        "render", "Render frames headless (EGL) into PNG files: G-buffer, ray-traced reflections, final pass");
    auto args = std::make_shared<RenderArgs>();
    args->frame.add_to(*cmd);
    cmd->add_option("--frames", args->frames, "frames to render")->check(CLI::Range(1, 1000000))->capture_default_str();
    cmd->add_option("-o,--output", args->output,
                    "PNG to write (the last frame), or a pattern such as frames/%04d.png (every frame)")
        ->capture_default_str();
    cmd->add_option("--stats", args->stats, "write each frame's stage timings to this JSON file");
    return {cmd, [args] { return run_render(*args); }};
}

}  // namespace glint::app
