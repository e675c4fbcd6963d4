// glint_bench: rays per second of Glint's tracers on dragon-room and the default scene.
// Every case checks its answers against the serial reference once, untimed, before timing.
//
//   glint_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
//
// A frame, as timed here, is what the renderer pays each frame: flattening the scene's
// triangles afresh and tracing every ray.

#include <benchmark/benchmark.h>

#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <cstring>
#include <memory>
#include <thread>

#include "bench_scenes.h"
#include "case_threads.h"
#if GLINT_HAVE_EMBREE
#include "embree_peer.h"
#endif
#include "filter_case.h"
#include "leaf_case.h"
#include "machine_ceiling.h"
#include "machine_context.h"
#include "paired_frames.h"
#include "paired_options.h"
#include "per_cpu_frames.h"
#include "triangle_passes.h"
#include "glint/dacrt.h"
#include "glint/flat_scene.h"
#include "glint/isa.h"
#include "simd/kernels.h"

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

#if GLINT_HAVE_EMBREE
// Embree's frame for a fully dynamic scene: copy the frame's vertices in, rebuild (LOW) or
// refit the BVH, trace. With rebuild = false and MEDIUM quality: trace alone on a BVH built
// once (the static bound).
enum class EmbreeMode { rebuild_low, refit, static_medium };

void BM_Embree(benchmark::State& state, std::string scene_name, RayKind kind, EmbreeMode mode) {
    const BenchScene& s = bench_scene(scene_name);
    const CheckedRays checked(s, kind);  // the hits Embree's are compared with
    const std::vector<Ray>& rays = checked.rays;
    CaseThreads threads(static_cast<int>(state.range(0)));
    std::vector<RTCRayHit> hits;
    std::unique_ptr<EmbreeScene> embree;
    threads.run([&] {
        embree = std::make_unique<EmbreeScene>(
            s.flat, mode == EmbreeMode::static_medium ? RTC_BUILD_QUALITY_MEDIUM : RTC_BUILD_QUALITY_LOW,
            mode == EmbreeMode::refit);
        embree->trace(rays, hits);  // untimed warm-up
    });
    for (auto _ : state) {
        threads.run([&] {
            if (mode != EmbreeMode::static_medium) embree->update(s.flat);
            embree->trace(rays, hits);
        });
        benchmark::DoNotOptimize(hits.data());
    }
    state.counters["threads"] = threads.count();
    state.counters["rays"] = static_cast<double>(rays.size());
    state.counters["same_prim_as_glint"] = agreement(hits, checked.reference);
    state.counters["rays_per_s"] = benchmark::Counter(
        static_cast<double>(rays.size()), benchmark::Counter::kIsIterationInvariantRate);
}

// Glint's frame and Embree's in turn (paired_frames.h), in one arena of N threads: on this
// machine, whose speed drifts by tens of percent within minutes, the separate cases above
// compare Glint and Embree at different moments even when interleaved. Counters: ms_embree
// and ms_glint (means), and glint_speedup, Embree's time over Glint's (above 1, Glint's
// frame is the shorter).
void BM_GlintVsEmbree(benchmark::State& state, std::string scene_name, RayKind kind,
                      EmbreeMode mode) {
    const BenchScene& s = bench_scene(scene_name);
    const CheckedRays checked(s, kind);  // untimed: the answers must not change
    const std::vector<Ray>& rays = checked.rays;
    std::vector<Hit> hits(rays.size());
    CaseThreads threads(static_cast<int>(state.range(0)));
    std::vector<RTCRayHit> embree_hits;
    std::unique_ptr<EmbreeScene> embree;
    threads.run([&] {
        embree = std::make_unique<EmbreeScene>(s.flat, RTC_BUILD_QUALITY_LOW,
                                               mode == EmbreeMode::refit);
    });
    FlatScene flat;
    DacrtWorkspace workspace;
    const auto embree_frame = [&] {
        threads.run([&] {
            embree->update(s.flat);
            embree->trace(rays, embree_hits);
        });
    };
    const auto glint_frame = [&] {
        threads.run([&] {
            flatten(s.scene, flat);
            trace_dacrt(flat, rays, hits, DacrtOptions{}, workspace);
        });
    };
    for (int i = 0; i < 5; ++i) embree_frame(), glint_frame();  // untimed, as in BM_Dacrt
    const PairedSeconds seconds = time_pairs(state, embree_frame, glint_frame);
    if (!checked.match(hits)) {
        state.SkipWithError("hits differ from the serial reference");
        return;
    }
    set_pair_counters(state, seconds, "ms_embree", "ms_glint", "glint_speedup");
    state.counters["same_prim_as_glint"] = agreement(embree_hits, checked.reference);
    state.counters["threads"] = threads.count();
}

void register_embree(const char* scene, RayKind kind, int cores) {
    const std::pair<EmbreeMode, const char*> modes[] = {{EmbreeMode::rebuild_low, "embree-rebuild-low"},
                                                        {EmbreeMode::refit, "embree-refit"},
                                                        {EmbreeMode::static_medium, "embree-static-medium"}};
    for (const auto& [mode, label] : modes) {
        const std::string name = std::string(label) + "/" + scene + "/" + to_string(kind);
        benchmark::RegisterBenchmark(name.c_str(), BM_Embree, std::string(scene), kind, mode)
            ->DenseRange(1, 2 * cores)
            ->ArgName("threads")
            ->Unit(benchmark::kMillisecond)
            ->UseRealTime()
            ->MinTime(0.5);
    }
    const std::pair<EmbreeMode, const char*> paired[] = {
        {EmbreeMode::rebuild_low, "glint-vs-embree-low"},
        {EmbreeMode::refit, "glint-vs-embree-refit"}};
    for (const auto& [mode, label] : paired) {
        const std::string name = std::string(label) + "/" + scene + "/" + to_string(kind);
        benchmark::RegisterBenchmark(name.c_str(), BM_GlintVsEmbree, std::string(scene), kind,
                                     mode)
            ->DenseRange(1, cores)
            ->ArgName("threads")
            ->Unit(benchmark::kMillisecond)
            ->UseManualTime()
            ->MinTime(0.5);
    }
}
#endif

// A leaf kernel alone, per ISA (leaf_case.h): all pairs of one leaf of `rays` x
// `triangles`, with the rays in the lanes or, `triangle_lanes`, the triangles. Its closest
// hits must be the scalar kernel's, bit for bit.
void BM_LeafKernel(benchmark::State& state, Isa isa, std::size_t rays, std::size_t triangles,
                   bool triangle_lanes) {
    if (!isa_supported(isa)) {
        state.SkipWithError("this CPU does not support the ISA");
        return;
    }
    const LeafCase leaf(rays, triangles);
    std::vector<float> best_t, best_prim, expected_t, expected_prim;
    const simd::Kernels kernels = simd::kernels(isa);
    const simd::LeafKernel kernel = triangle_lanes ? kernels.leaf_triangle_lanes : kernels.leaf;
    for (auto _ : state) {
        leaf.run(kernel, best_t, best_prim);
        benchmark::DoNotOptimize(best_prim.data());
    }
    leaf.run(simd::kernels(Isa::scalar).leaf, expected_t, expected_prim);
    const auto same_bits = [rays](const std::vector<float>& a, const std::vector<float>& b) {
        return std::memcmp(a.data(), b.data(), rays * sizeof(float)) == 0;
    };
    if (!same_bits(best_t, expected_t) || !same_bits(best_prim, expected_prim)) {
        state.SkipWithError("the kernel finds other hits than the scalar kernel");
    }
    state.counters["pairs_per_s"] = benchmark::Counter(
        static_cast<double>(leaf.pairs()), benchmark::Counter::kIsIterationInvariantRate);
}

// The split kernel alone, on rays in cache. The timer covers the kernel only, not the copy
// that gives each call the same input. The rays each side keeps must be the scalar path's.
void BM_FilterKernel(benchmark::State& state, Isa isa) {
    if (!isa_supported(isa)) {
        state.SkipWithError("this CPU does not support the ISA");
        return;
    }
    FilterCase filter;
    const simd::SplitKernel kernel = simd::kernels(isa).split;
    const simd::SplitResult expected = filter.run(simd::kernels(Isa::scalar).split);
    simd::SplitResult found{};
    for (auto _ : state) {
        filter.reset();
        const auto start = std::chrono::steady_clock::now();
        found = filter.run(kernel);
        const auto stop = std::chrono::steady_clock::now();
        benchmark::DoNotOptimize(found);
        state.SetIterationTime(std::chrono::duration<double>(stop - start).count());
    }
    if (found.near.count != expected.near.count || found.far.count != expected.far.count) {
        state.SkipWithError("the kernel keeps other rays than the scalar path");
    }
    state.counters["near"] = static_cast<double>(expected.near.count);
    state.counters["far"] = static_cast<double>(expected.far.count);
    state.counters["box_tests_per_s"] =
        benchmark::Counter(static_cast<double>(2 * FilterCase::kRays),
                           benchmark::Counter::kIsIterationInvariantRate);
}

void register_all() {
    for (Isa isa : {Isa::scalar, Isa::sse4, Isa::avx2, Isa::avx512}) {
        const std::string isa_name(to_string(isa));
        benchmark::RegisterBenchmark(("leaf/" + isa_name).c_str(), BM_LeafKernel, isa, 4096, 64,
                                     false)
            ->Unit(benchmark::kMicrosecond);
        // A leaf by cost as the full dragon's reflection rays have them with AVX2: a dozen
        // rays, hundreds of triangles (docs/tracer.md, "Leaves by cost").
        for (const bool triangle_lanes : {false, true}) {
            const std::string name = "leaf-few-rays/" + isa_name +
                                     (triangle_lanes ? "/triangles-in-lanes" : "/rays-in-lanes");
            benchmark::RegisterBenchmark(name.c_str(), BM_LeafKernel, isa, 12, 768,
                                         triangle_lanes)
                ->Unit(benchmark::kMicrosecond);
        }
        benchmark::RegisterBenchmark(("filter/" + isa_name).c_str(), BM_FilterKernel, isa)
            ->Unit(benchmark::kMicrosecond)
            ->UseManualTime();
        benchmark::RegisterBenchmark(("dacrt-isa/dragon-room:4/reflect/" + isa_name).c_str(),
                                     BM_DacrtIsa, std::string("dragon-room:4"), RayKind::reflect, isa)
            ->Unit(benchmark::kMillisecond)
            ->UseRealTime();
    }
    const int cores = static_cast<int>(std::thread::hardware_concurrency());
    for (const char* scene : {"default", "dragon-room:4", "dragon-room:3", "dragon-room:2", "dragon-room:1"}) {
        for (RayKind kind : {RayKind::primary, RayKind::reflect, RayKind::diffuse}) {
            const std::string name = std::string("dacrt/") + scene + "/" + to_string(kind);
            benchmark::RegisterBenchmark(name.c_str(), BM_Dacrt, std::string(scene), kind, DacrtOptions{})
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
                benchmark::RegisterBenchmark((label + std::string(scene) + "/" + to_string(kind)).c_str(),
                                             BM_Dacrt, std::string(scene), kind, options)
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
            register_embree(scene, kind, cores);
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
        benchmark::RegisterBenchmark((std::string("flatten/") + scene).c_str(), BM_Flatten, std::string(scene))
            ->DenseRange(1, 2 * cores)
            ->ArgName("threads")
            ->Unit(benchmark::kMillisecond)
            ->UseRealTime();
    }
    register_machine_ceiling(cores);
    register_paired_options(cores);
    register_triangle_passes();
    for (const char* scene : {"default", "dragon-room:4", "dragon-room:3", "dragon-room:2", "dragon-room:1"}) {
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
