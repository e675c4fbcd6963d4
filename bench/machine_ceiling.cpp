// Two perfectly parallel frames with no shared data, timed as dacrt-speedup/ times the
// tracer's: `compute`, dependent float arithmetic in registers (what the leaves are when
// their data is in L1), and `stream`, copying buffers far larger than the caches (what the
// splits of the large nodes are). On these shared virtual machines their speedups move from
// run to run; a tracer's speedup read beside them says how much of a shortfall is the
// machine's. And machine-cpus/compute: the compute frame on each CPU alone, whose speeds
// can differ.

#include "machine_ceiling.h"

#include <benchmark/benchmark.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <cstddef>
#include <cstring>
#include <utility>
#include <vector>

#include "paired_frames.h"
#include "per_cpu_frames.h"

namespace glint::bench {
namespace {

// Each frame is this many independent chunks, enough for any thread count benchmarked.
constexpr int kChunks = 64;

// A chain of dependent multiply-adds: about 60 ms a frame at one thread here, like a frame
// of the full dragon.
float compute_chunk(float seed) {
    constexpr int kSteps = 400'000;
    float a = seed, b = 0.5f;
    for (int i = 0; i < kSteps; ++i) {
        a = a * 0.999999f + b;
        b = b * 1.000001f - 0.1f * a;
    }
    return a + b;
}

// A compute frame: the chunks as tasks of `arena`.
void compute_frame(tbb::task_arena& arena, std::vector<float>& results) {
    arena.execute([&] {
        tbb::parallel_for(0, kChunks, [&](int c) { results[c] = compute_chunk(float(c)); });
    });
    benchmark::DoNotOptimize(results.data());
}

void BM_MachineCompute(benchmark::State& state) {
    const auto threads = static_cast<int>(state.range(0));
    const tbb::global_control limit(tbb::global_control::max_allowed_parallelism,
                                    static_cast<std::size_t>(threads));
    tbb::task_arena one(1), many(threads);
    std::vector<float> results(kChunks);
    const auto frame = [&](tbb::task_arena& arena) { compute_frame(arena, results); };
    frame(one), frame(many);  // untimed warm-up: TBB's start-up
    time_frame_pairs(state, [&] { frame(one); }, [&] { frame(many); });
    state.counters["threads"] = threads;
}

void BM_MachineStream(benchmark::State& state) {
    constexpr std::size_t kBytes = std::size_t{64} << 20, kChunkBytes = kBytes / kChunks;
    constexpr int kPasses = 4;
    const auto threads = static_cast<int>(state.range(0));
    const tbb::global_control limit(tbb::global_control::max_allowed_parallelism,
                                    static_cast<std::size_t>(threads));
    tbb::task_arena one(1), many(threads);
    std::vector<char> from(kBytes, 1), to(kBytes, 0);  // touched here: no page faults timed
    const auto frame = [&](tbb::task_arena& arena) {
        arena.execute([&] {
            tbb::parallel_for(0, kChunks, [&](int c) {
                const std::size_t at = static_cast<std::size_t>(c) * kChunkBytes;
                for (int pass = 0; pass < kPasses; ++pass) {
                    std::memcpy(to.data() + at, from.data() + at, kChunkBytes);
                }
            });
        });
        benchmark::DoNotOptimize(to.data());
    };
    frame(one), frame(many);
    time_frame_pairs(state, [&] { frame(one); }, [&] { frame(many); });
    state.counters["threads"] = threads;
}

// The compute frame at one thread on each CPU alone (per_cpu_frames.h).
void BM_MachineCpus(benchmark::State& state) {
    const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    tbb::task_arena one(1);  // runs on the calling thread
    std::vector<float> results(kChunks);
    time_frames_per_cpu(state, [&] { compute_frame(one, results); });
}

}  // namespace

void register_machine_ceiling(int cores) {
    using Case = void (*)(benchmark::State&);
    const std::pair<const char*, Case> cases[] = {{"machine-speedup/compute", BM_MachineCompute},
                                                  {"machine-speedup/stream", BM_MachineStream}};
    for (const auto& [name, function] : cases) {
        benchmark::RegisterBenchmark(name, function)
            ->DenseRange(2, 2 * cores)
            ->ArgName("threads")
            ->Unit(benchmark::kMillisecond)
            ->UseManualTime()
            ->MinTime(1.0);
    }
    benchmark::RegisterBenchmark("machine-cpus/compute", BM_MachineCpus)
        ->Unit(benchmark::kMillisecond)
        ->UseManualTime()
        ->MinTime(1.0);
}

}  // namespace glint::bench
