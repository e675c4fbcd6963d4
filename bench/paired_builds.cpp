// glint_ab: two builds of the tracer, frame by frame in one process.
//
//   glint_ab --build_a=A.so --build_b=B.so [Google Benchmark flags]
//
// scripts/ab-builds REV_A REV_B makes the two shared objects and runs this. On a machine
// whose speed drifts by tens of percent within minutes, two builds timed one after the other
// differ by more than most changes do; frames of both in turn (paired_frames.h) share the
// machine's slow spells. Case ab/SCENE/RAYS/threads:N traces the rays with each build in
// turn at N threads (trace only: the scene is flattened once, by this program). Counters:
// ms_a and ms_b, each build's mean frame, and b_speedup, A's time over B's (above 1, B is
// faster). Both builds' hits must equal this program's tracer's, bit for bit.

#include <benchmark/benchmark.h>

#include <tbb/global_control.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <exception>
#include <memory>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "bench_scenes.h"
#include "machine_context.h"
#include "paired_frames.h"
#include "tracer_build.h"

namespace glint::bench {
namespace {

void BM_PairedBuilds(benchmark::State& state, TracerBuild* a, TracerBuild* b,
                     std::string scene_name, RayKind kind) {
    const BenchScene& s = bench_scene(scene_name);
    const std::vector<Ray>& rays = s.rays(kind);
    std::vector<Hit> reference(rays.size()), hits_a(rays.size()), hits_b(rays.size());
    trace_dacrt(s.flat, rays, reference);
    const auto threads = static_cast<std::size_t>(state.range(0));
    const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    const DacrtOptions options;
    const auto frame_a = [&] { a->trace(s.flat, rays, hits_a, options); };
    const auto frame_b = [&] { b->trace(s.flat, rays, hits_b, options); };
    for (int i = 0; i < 5; ++i) frame_a(), frame_b();  // untimed warm-up, as in glint_bench
    const PairedSeconds seconds = time_pairs(state, frame_a, frame_b);
    const std::size_t bytes = rays.size() * sizeof(Hit);
    if (std::memcmp(hits_a.data(), reference.data(), bytes) != 0 ||
        std::memcmp(hits_b.data(), reference.data(), bytes) != 0) {
        state.SkipWithError("a build's hits differ from this program's tracer's");
        return;
    }
    set_pair_counters(state, seconds, "ms_a", "ms_b", "b_speedup");
    state.counters["threads"] = static_cast<double>(threads);
}

void register_all(TracerBuild& a, TracerBuild& b) {
    const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    for (const char* scene : {"dragon-room:4", "dragon-room:3", "dragon-room:2", "dragon-room:1"}) {
        for (RayKind kind : {RayKind::reflect, RayKind::diffuse, RayKind::primary}) {
            const std::string name = std::string("ab/") + scene + "/" + to_string(kind);
            auto* bench = benchmark::RegisterBenchmark(name.c_str(), BM_PairedBuilds, &a, &b,
                                                       std::string(scene), kind);
            bench->Arg(1);
            if (cores > 1) bench->Arg(cores);
            bench->ArgName("threads")->UseManualTime()->Unit(benchmark::kMillisecond);
        }
    }
}

// Takes --NAME=VALUE out of argv, for Google Benchmark's parser not to see it.
std::string take_flag(int& argc, char** argv, std::string_view name) {
    const std::string prefix = "--" + std::string(name) + "=";
    std::string value;
    int kept = 1;
    for (int i = 1; i < argc; ++i) {
        if (std::string_view(argv[i]).starts_with(prefix)) {
            value = argv[i] + prefix.size();
        } else {
            argv[kept++] = argv[i];
        }
    }
    argc = kept;
    return value;
}

}  // namespace
}  // namespace glint::bench

int main(int argc, char** argv) {
    const std::string path_a = glint::bench::take_flag(argc, argv, "build_a");
    const std::string path_b = glint::bench::take_flag(argc, argv, "build_b");
    if (path_a.empty() || path_b.empty()) {
        std::fprintf(stderr,
                     "usage: glint_ab --build_a=A.so --build_b=B.so [Google Benchmark flags]\n"
                     "(scripts/ab-builds REV_A REV_B builds both and runs this)\n");
        return 2;
    }
    std::unique_ptr<glint::bench::TracerBuild> a, b;
    try {
        a = std::make_unique<glint::bench::TracerBuild>(path_a);
        b = std::make_unique<glint::bench::TracerBuild>(path_b);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "glint_ab: %s\n", e.what());
        return 1;
    }
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;
    glint::bench::register_all(*a, *b);
    glint::bench::add_machine_context();
    benchmark::AddCustomContext("build_a", path_a);
    benchmark::AddCustomContext("build_b", path_b);
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
