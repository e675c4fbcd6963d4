#include "paired_options.h"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <limits>
#include <string>
#include <vector>

#include "bench_scenes.h"
#include "case_threads.h"
#include "paired_frames.h"
#include "glint/dacrt.h"
#include "glint/flat_scene.h"

namespace glint::bench {
namespace {

// A frame's settings: the tracer's options and flatten's record order.
struct FrameSettings {
    DacrtOptions options;
    RecordOrder order = RecordOrder::spatial;
};

// Counters: ms_default and ms_variant (means), and default_speedup, the variant's time over
// the default's (above 1, the default is faster). Each side flattens into its own scene and
// keeps its own workspace, as a renderer with either setting would.
void BM_PairedOptions(benchmark::State& state, std::string scene_name, RayKind kind,
                      FrameSettings variant) {
    const BenchScene& s = bench_scene(scene_name);
    const CheckedRays checked(s, kind);  // untimed: the answers must not change
    const std::vector<Ray>& rays = checked.rays;
    std::vector<Hit> hits(rays.size());
    CaseThreads threads(static_cast<int>(state.range(0)));
    struct Side {
        FrameSettings settings;
        FlatScene flat;
        DacrtWorkspace workspace;
    };
    Side by_default{FrameSettings{}, {}, {}}, varied{variant, {}, {}};
    bool all_identical = true;
    const auto frame = [&](Side& side) {
        threads.run([&] {
            flatten(s.scene, side.flat, side.settings.order);
            trace_dacrt(side.flat, rays, hits, side.settings.options, side.workspace);
        });
    };
    const auto checked_frame = [&](Side& side) {
        frame(side);
        all_identical &= checked.match(hits);
    };
    for (int i = 0; i < 5; ++i) checked_frame(by_default), checked_frame(varied);  // untimed
    const PairedSeconds seconds =
        time_pairs(state, [&] { frame(varied); }, [&] { frame(by_default); });
    if (!all_identical) {
        state.SkipWithError("hits differ from the serial reference");
        return;
    }
    set_pair_counters(state, seconds, "ms_variant", "ms_default", "default_speedup");
    state.counters["threads"] = threads.count();
}

}  // namespace

void register_paired_options(int cores) {
    FrameSettings serial_root;
    serial_root.options.parallel_split_min_rays = std::numeric_limits<std::size_t>::max();
    const FrameSettings records_by_id{DacrtOptions{}, RecordOrder::by_id};
    for (const char* scene : {"dragon-room:4", "dragon-room:3", "dragon-room:2", "dragon-room:1"}) {
        for (RayKind kind : {RayKind::primary, RayKind::reflect, RayKind::diffuse}) {
            const std::string name = std::string("serial-root/") + scene + "/" + to_string(kind);
            benchmark::RegisterBenchmark(name.c_str(), BM_PairedOptions, std::string(scene), kind,
                                         serial_root)
                ->DenseRange(2, std::max(cores, 2))
                ->ArgName("threads")
                ->Unit(benchmark::kMillisecond)
                ->UseManualTime()
                ->MinTime(0.5);
            const std::string by_id = std::string("record-order/") + scene + "/" + to_string(kind);
            auto* records = benchmark::RegisterBenchmark(by_id.c_str(), BM_PairedOptions,
                                                         std::string(scene), kind, records_by_id);
            records->Arg(1);
            if (cores > 1) records->Arg(cores);
            records->ArgName("threads")
                ->Unit(benchmark::kMillisecond)
                ->UseManualTime()
                ->MinTime(0.5);
        }
    }
}

}  // namespace glint::bench
