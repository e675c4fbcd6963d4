// glint_bench: rays per second of Glint's tracers on dragon-room and the default scene.
// Every case checks its answers against the serial reference once, untimed, before timing.
//
//   glint_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
//
// A frame, as timed here, is what the renderer pays each frame: flattening the scene's
// triangles afresh and tracing every ray.
//
// The tracer's own cases are here. The others register from their own files: the kernels
// alone (kernel_cases.cpp), Embree (embree_cases.cpp), the machine's own frames
// (machine_ceiling.cpp), default-against-variant pairs (paired_options.cpp) and the
// triangle passes (triangle_passes.cpp).

#include <benchmark/benchmark.h>

#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <string>
#include <thread>
#include <vector>

#include "bench_scenes.h"
#include "case_threads.h"
#if GLINT_HAVE_EMBREE
#include "embree_cases.h"
#endif
#include "kernel_cases.h"
#include "line_transfer.h"
#include "machine_ceiling.h"
#include "machine_context.h"
#include "paired_frames.h"
#include "paired_options.h"
#include "per_cpu_frames.h"
#include "triangle_passes.h"
#include "glint/dacrt.h"
#include "glint/flat_scene.h"
#include "glint/isa.h"

namespace glint::bench {
namespace {

// Serial thesis DACRT: flatten + trace per iteration.
void BM_SerialReference(benchmark::State& state, std::string scene_name, RayKind kind) {
    const BenchScene& s = bench_scene(scene_name);
    const std::vector<Ray>& rays = s.rays(kind);
    std::vector<Hit> hits(rays.size());
    FlatScene flat;
    flatten(s.scene, flat);
    trace_dacrt_reference(flat, rays, hits);  // untimed warm-up
    for (auto _ : state) {
        flatten(s.scene, flat);
        trace_dacrt_reference(flat, rays, hits);
        benchmark::DoNotOptimize(hits.data());
    }
    state.counters["rays"] = static_cast<double>(rays.size());
    state.counters["triangles"] = static_cast<double>(flat.size());
    state.counters["rays_per_s"] = benchmark::Counter(
        static_cast<double>(rays.size()), benchmark::Counter::kIsIterationInvariantRate);
}

// Task-parallel DACRT at a thread limit: flatten + trace per iteration.
void BM_Dacrt(benchmark::State& state, std::string scene_name, RayKind kind, DacrtOptions options) {
    const BenchScene& s = bench_scene(scene_name);
    const CheckedRays checked(s, kind);  // untimed: the answers must not change
    const std::vector<Ray>& rays = checked.rays;
    std::vector<Hit> hits(rays.size());
    CaseThreads threads(static_cast<int>(state.range(0)));
    FlatScene flat;
    DacrtWorkspace workspace;  // kept across frames, as the renderer does
    DacrtStats stats;
    const auto frame = [&] {
        threads.run([&] {
            flatten(s.scene, flat);
            stats = trace_dacrt(flat, rays, hits, options, workspace);
        });
    };
    // Untimed warm-up frames: first-touch page faults, the workspace's pools reaching their
    // sizes and TBB's start-up are not a frame's cost in a renderer that runs for minutes.
    for (int i = 0; i < 5; ++i) frame();
    for (auto _ : state) {
        frame();
        benchmark::DoNotOptimize(hits.data());
    }
    if (!checked.match(hits)) {
        state.SkipWithError("hits differ from the serial reference");
    }
    state.counters["threads"] = threads.count();
    state.counters["rays"] = static_cast<double>(rays.size());
    state.counters["rays_per_s"] = benchmark::Counter(
        static_cast<double>(rays.size()), benchmark::Counter::kIsIterationInvariantRate);
    // How many times the frame's splits read the scene's triangles (the last frame's).
    state.counters["triangle_levels"] = static_cast<double>(stats.triangles_split) /
                                        static_cast<double>(flat.triangles.size());
}

// The thread scaling of a frame, paired (paired_frames.h): the 1-thread and the N-thread
// frames each have their own arena, scene copy and workspace.
void BM_DacrtSpeedup(benchmark::State& state, std::string scene_name, RayKind kind) {
    const BenchScene& s = bench_scene(scene_name);
    const CheckedRays checked(s, kind);  // untimed: the answers must not change
    const std::vector<Ray>& rays = checked.rays;
    std::vector<Hit> hits(rays.size());
    const auto threads = static_cast<int>(state.range(0));
    const tbb::global_control limit(tbb::global_control::max_allowed_parallelism,
                                    static_cast<std::size_t>(threads));
    struct Side {
        explicit Side(int threads) : arena(threads) {}
        tbb::task_arena arena;
        FlatScene flat;
        DacrtWorkspace workspace;
    };
    Side one(1), many(threads);
    const auto frame = [&](Side& side) {
        side.arena.execute([&] {
            flatten(s.scene, side.flat);
            trace_dacrt(side.flat, rays, hits, DacrtOptions{}, side.workspace);
        });
    };
    for (int i = 0; i < 5; ++i) frame(one), frame(many);  // untimed warm-up, as in BM_Dacrt
    time_frame_pairs(state, [&] { frame(one); }, [&] { frame(many); });
    if (!checked.match(hits)) {
        state.SkipWithError("hits differ from the serial reference");
    }
    state.counters["threads"] = threads;
}

// Glint's 1-thread frame on each CPU alone (per_cpu_frames.h), read beside dacrt-speedup/:
// which CPU a 1-thread frame runs on can move the speedup as much as the tracer does.
void BM_DacrtCpus(benchmark::State& state, std::string scene_name, RayKind kind) {
    const BenchScene& s = bench_scene(scene_name);
    const CheckedRays checked(s, kind);  // untimed: the answers must not change
    const std::vector<Ray>& rays = checked.rays;
    std::vector<Hit> hits(rays.size());
    const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    tbb::task_arena one(1);  // runs on the calling thread
    FlatScene flat;
    DacrtWorkspace workspace;
    const auto frame = [&] {
        one.execute([&] {
            flatten(s.scene, flat);
            trace_dacrt(flat, rays, hits, DacrtOptions{}, workspace);
        });
    };
    for (int i = 0; i < 5; ++i) frame();  // untimed warm-up, as in BM_Dacrt
    time_frames_per_cpu(state, frame);
    if (!checked.match(hits)) {
        state.SkipWithError("hits differ from the serial reference");
    }
}

// The whole tracer with its leaves forced to one ISA (1 thread, warm workspace).
void BM_DacrtIsa(benchmark::State& state, std::string scene_name, RayKind kind, Isa isa) {
    if (!isa_supported(isa)) {
        state.SkipWithError("this CPU does not support the ISA");
        return;
    }
    const BenchScene& s = bench_scene(scene_name);
    const CheckedRays checked(s, kind);  // untimed: the answers must not change
    const std::vector<Ray>& rays = checked.rays;
    std::vector<Hit> hits(rays.size());
    DacrtOptions options;
    options.isa = isa;
    DacrtWorkspace workspace;
    tbb::task_arena arena(1);
    arena.execute([&] { trace_dacrt(s.flat, rays, hits, options, workspace); });  // warm-up
    for (auto _ : state) {
        arena.execute([&] { trace_dacrt(s.flat, rays, hits, options, workspace); });
        benchmark::DoNotOptimize(hits.data());
    }
    if (!checked.match(hits)) {
        state.SkipWithError("hits differ from the serial reference");
    }
    state.counters["rays_per_s"] = benchmark::Counter(
        static_cast<double>(rays.size()), benchmark::Counter::kIsIterationInvariantRate);
}

// Flattening alone: the part of a frame that does not depend on rays.
void BM_Flatten(benchmark::State& state, std::string scene_name) {
    const BenchScene& s = bench_scene(scene_name);
    CaseThreads threads(static_cast<int>(state.range(0)));
    FlatScene flat;
    threads.run([&] { flatten(s.scene, flat); });  // untimed warm-up: first-touch page faults
    for (auto _ : state) {
        threads.run([&] { flatten(s.scene, flat); });
        benchmark::DoNotOptimize(flat.intersect.data());
    }
    state.counters["triangles"] = static_cast<double>(flat.size());
}


void register_all() {
    for (Isa isa : {Isa::scalar, Isa::sse4, Isa::avx2, Isa::avx512}) {
        const std::string isa_name(to_string(isa));
        register_kernel_cases(isa);
        benchmark::RegisterBenchmark(("dacrt-isa/dragon-room:4/reflect/" + isa_name).c_str(),
                                     BM_DacrtIsa, std::string("dragon-room:4"), RayKind::reflect,
                                     isa)
            ->Unit(benchmark::kMillisecond)
            ->UseRealTime();
    }
    const int cores = static_cast<int>(std::thread::hardware_concurrency());
    const char* const scenes[] = {"default", "dragon-room:4", "dragon-room:3", "dragon-room:2",
                                  "dragon-room:1"};
    for (const char* scene : scenes) {
        for (RayKind kind : {RayKind::primary, RayKind::reflect, RayKind::diffuse}) {
            const std::string name = std::string("dacrt/") + scene + "/" + to_string(kind);
            benchmark::RegisterBenchmark(name.c_str(), BM_Dacrt, std::string(scene), kind,
                                         DacrtOptions{})
                ->DenseRange(1, 2 * cores)
                ->ArgName("threads")
                ->Unit(benchmark::kMillisecond)
                ->UseRealTime()
                ->MinTime(0.5);
            // The same at all cores with the thesis's leaf rule alone (no leaves by cost),
            DacrtOptions thesis_leaves;
            thesis_leaves.leaf_cost_ratio = 0;
            // And with the binned SAH split instead of the one-pass midpoint.
            DacrtOptions sah;
            sah.split = DacrtSplit::binned_sah;
            for (const auto& [label, options] : {std::pair{"dacrt-thesis-leaves/", thesis_leaves},
                                                 std::pair{"dacrt-sah/", sah}}) {
                const std::string variant = label + std::string(scene) + "/" + to_string(kind);
                benchmark::RegisterBenchmark(variant.c_str(), BM_Dacrt, std::string(scene), kind,
                                             options)
                    ->Arg(cores)
                    ->ArgName("threads")
                    ->Unit(benchmark::kMillisecond)
                    ->UseRealTime()
                    ->MinTime(0.5);
            }
            // And with every split that does not spawn filtering in place, as the thesis's
            // do (DacrtOptions::serial_copy_factor), at 1 to all cores.
            DacrtOptions in_place;
            in_place.serial_copy_factor = 0;
            const std::string in_place_name =
                std::string("dacrt-in-place/") + scene + "/" + to_string(kind);
            benchmark::RegisterBenchmark(in_place_name.c_str(), BM_Dacrt, std::string(scene),
                                         kind, in_place)
                ->DenseRange(1, cores)
                ->ArgName("threads")
                ->Unit(benchmark::kMillisecond)
                ->UseRealTime()
                ->MinTime(0.5);
        }
#if GLINT_HAVE_EMBREE
        for (RayKind kind : {RayKind::primary, RayKind::reflect, RayKind::diffuse}) {
            register_embree_cases(scene, kind, cores);
        }
#endif
        for (RayKind kind : {RayKind::primary, RayKind::reflect, RayKind::diffuse}) {
            const std::string name = std::string("dacrt-speedup/") + scene + "/" + to_string(kind);
            benchmark::RegisterBenchmark(name.c_str(), BM_DacrtSpeedup, std::string(scene), kind)
                ->DenseRange(2, 2 * cores)
                ->ArgName("threads")
                ->Unit(benchmark::kMillisecond)
                ->UseManualTime()
                ->MinTime(1.0);
            benchmark::RegisterBenchmark(
                (std::string("dacrt-cpus/") + scene + "/" + to_string(kind)).c_str(),
                BM_DacrtCpus, std::string(scene), kind)
                ->Unit(benchmark::kMillisecond)
                ->UseManualTime()
                ->MinTime(1.0);
        }
        benchmark::RegisterBenchmark((std::string("flatten/") + scene).c_str(), BM_Flatten,
                                     std::string(scene))
            ->DenseRange(1, 2 * cores)
            ->ArgName("threads")
            ->Unit(benchmark::kMillisecond)
            ->UseRealTime();
    }
    register_machine_ceiling(cores);
    register_line_transfer();
    register_paired_options(cores);
    register_triangle_passes();
    for (const char* scene : scenes) {
        for (RayKind kind : {RayKind::primary, RayKind::reflect, RayKind::diffuse}) {
            const std::string name = std::string("serial/") + scene + "/" + to_string(kind);
            benchmark::RegisterBenchmark(name.c_str(), BM_SerialReference, std::string(scene), kind)
                ->Unit(benchmark::kMillisecond)
                ->UseRealTime()
                ->MinTime(0.5);
        }
    }
}

}  // namespace
}  // namespace glint::bench

int main(int argc, char** argv) {
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    glint::bench::register_all();
    glint::bench::add_machine_context();
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
