#include "embree_cases.h"

#include <benchmark/benchmark.h>

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "case_threads.h"
#include "embree_peer.h"
#include "paired_frames.h"
#include "glint/dacrt.h"
#include "glint/flat_scene.h"

namespace glint::bench {
namespace {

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
            s.flat,
            mode == EmbreeMode::static_medium ? RTC_BUILD_QUALITY_MEDIUM : RTC_BUILD_QUALITY_LOW,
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

}  // namespace

void register_embree_cases(const char* scene, RayKind kind, int cores) {
    const std::pair<EmbreeMode, const char*> modes[] = {
        {EmbreeMode::rebuild_low, "embree-rebuild-low"},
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

}  // namespace glint::bench
