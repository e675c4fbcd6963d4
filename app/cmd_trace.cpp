#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include <tbb/global_control.h>

#include "cli_common.h"
#include "commands.h"
#include "glint/builtin_scenes.h"
#include "glint/dacrt.h"
#include "glint/flat_scene.h"
#include "glint/isa.h"
#include "glint/oracle.h"
#include "glint/ray_file.h"

namespace glint::app {

namespace {

struct TraceArgs {
    std::string scene, rays, out, tracer = "dacrt", isa = "auto", split = "midpoint";
    int threads = 0;
    bool json = false;
};

int run_trace(const TraceArgs& args) {
    // --threads: a process-wide limit, held for the whole command (0 = all cores).
    std::unique_ptr<tbb::global_control> limit;
    if (args.threads > 0) {
        limit = std::make_unique<tbb::global_control>(
            tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(args.threads));
    }
    const auto threads = tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism);

    const Isa isa = *parse_isa(args.isa);  // CLI11 has checked the name
    if (!isa_supported(isa)) throw UsageError("--isa " + args.isa + ": this CPU does not support it");
    const std::string isa_used(to_string(resolve_isa(isa)));
    const Scene scene = load_scene(args.scene);
    const std::vector<Ray> rays = read_rays(args.rays);
    if (rays.empty()) throw UsageError(args.rays + ": holds no rays: nothing to trace");

    // Timed: what a frame pays, flattening the scene and tracing.
    using Clock = std::chrono::steady_clock;
    const auto start = Clock::now();
    FlatScene flat;
    flatten(scene, flat);
    std::vector<Hit> hits(rays.size());
    if (args.tracer == "oracle") {
        trace_oracle(flat, rays, hits);
    } else if (args.tracer == "reference") {
        trace_dacrt_reference(flat, rays, hits);
    } else {
        DacrtOptions options;
        options.isa = isa;
        options.split = args.split == "median" ? DacrtSplit::median
                        : args.split == "sah"  ? DacrtSplit::binned_sah
                                               : DacrtSplit::midpoint;
        trace_dacrt(flat, rays, hits, options);
    }
    const double seconds = std::chrono::duration<double>(Clock::now() - start).count();

    write_hits(args.out, hits);

    std::size_t hit_count = 0;
    for (const Hit& h : hits) hit_count += h.is_hit() ? 1 : 0;
    const double mrays = seconds > 0 ? static_cast<double>(rays.size()) / seconds / 1e6 : 0.0;
    const std::string digest = hits_digest(hits);
    char line[512];
    if (args.json) {
        std::snprintf(line, sizeof line,
                      "{\"rays\":%zu,\"hits\":%zu,\"triangles\":%zu,\"threads\":%zu,"
                      "\"trace_seconds\":%.6f,\"mrays_per_s\":%.4f,\"hash\":\"%s\",\"isa\":\"%s\"}",
                      rays.size(), hit_count, flat.size(), threads, seconds, mrays, digest.c_str(),
                      isa_used.c_str());
        std::cout << line << '\n';
    } else {
        std::snprintf(line, sizeof line,
                      "scene      %s\ntriangles  %zu\nrays       %zu\nhits       %zu\n"
                      "threads    %zu\ntracer     %s (isa %s)\nseconds    %.6f (flatten + trace)\n"
                      "rate       %.3f Mrays/s\nhash       %s (SHA-256 of %s)\n",
                      scene.name.c_str(), flat.size(), rays.size(), hit_count, threads,
                      args.tracer.c_str(), isa_used.c_str(), seconds, mrays, digest.c_str(),
                      args.out.c_str());
        std::cout << line;
    }
    return 0;
}

}  // namespace

Command add_trace_command(CLI::App& app) {
    auto* cmd = app.add_subcommand("trace", "Trace a .rays file against a scene, write a .hits file");
    auto args = std::make_shared<TraceArgs>();
    add_scene_option(*cmd, args->scene);
    cmd->add_option("--rays", args->rays, "input .rays file")->required();
    cmd->add_option("--out", args->out, "output .hits file")->required();
    cmd->add_option("--threads", args->threads, "worker threads (0 = all cores)")
        ->check(CLI::Range(0, 4096));
    cmd->add_option("--tracer", args->tracer,
                    "dacrt (task-parallel divide and conquer), reference (the thesis's serial "
                    "DACRT) or oracle (brute force); all give identical hits")
        ->check(CLI::IsMember({"dacrt", "reference", "oracle"}));
    cmd->add_option("--isa", args->isa,
                    "SIMD width of the dacrt filters and leaves: auto (widest supported), "
                    "scalar, sse4, avx2, avx512; every choice gives identical hits")
        ->check(CLI::IsMember({"auto", "scalar", "sse4", "avx2", "avx512"}));
    cmd->add_option("--split", args->split,
                    "how dacrt splits a node's triangles: midpoint (one pass, the default), sah "
                    "(16 binned surface-area cuts) or median (the thesis's nth_element); every "
                    "choice gives identical hits")
        ->check(CLI::IsMember({"midpoint", "sah", "median"}));
    cmd->add_flag("--json", args->json, "print one line of JSON instead of the table");
    return {cmd, [args] { return run_trace(*args); }};
}

}  // namespace glint::app
