// Perfectly parallel frames that write nothing shared, timed in pairs as dacrt-speedup/ times
// the tracer's (machine-speedup/):
//  - `compute`: dependent float arithmetic in registers, bound by latency (what a leaf is
//    when it has few rays and its data is in L1);
//  - `leaf`: the tracer's own leaf kernel on a leaf full of rays, at its widest ISA:
//    independent vector arithmetic, bound by the core's vector units;
//  - `stream`: copying buffers far larger than the caches (what the splits of the large
//    nodes are).
// On these shared virtual machines their speedups move from run to run; a tracer's speedup
// read beside them says how much of a shortfall is the machine's. machine-cpus/ runs each
// frame on each CPU alone: their speeds can differ, and by more for one frame than another.

#include "machine_ceiling.h"

#include <benchmark/benchmark.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <cstddef>
#include <cstring>
#include <string>
#include <vector>

#include "leaf_case.h"
#include "paired_frames.h"
#include "per_cpu_frames.h"
#include "glint/isa.h"
#include "simd/kernels.h"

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

// Each frame below runs its chunks as tasks of the arena it is given.

// Every chunk is one compute_chunk.
class ComputeFrame {
public:
    void operator()(tbb::task_arena& arena) {
        arena.execute([&] {
            tbb::parallel_for(0, kChunks, [&](int c) { results_[c] = compute_chunk(float(c)); });
        });
        benchmark::DoNotOptimize(results_.data());
    }

private:
    std::vector<float> results_ = std::vector<float>(kChunks);
};

// Every chunk calls the leaf kernel kCalls times, with best-hit buffers of its own: about
// 60 ms a frame at one thread here. The rays and triangles are shared, read-only.
class LeafFrame {
public:
    void operator()(tbb::task_arena& arena) {
        arena.execute([&] {
            tbb::parallel_for(0, kChunks, [&](int c) {
                for (int call = 0; call < kCalls; ++call) {
                    leaf_.run(kernel_, best_t_[c], best_prim_[c]);
                }
            });
        });
        benchmark::DoNotOptimize(best_prim_.data());
    }

private:
    static constexpr int kCalls = 13;
    const LeafCase leaf_;
    const simd::LeafKernel kernel_ = simd::kernels(resolve_isa(Isa::automatic)).leaf;
    std::vector<std::vector<float>> best_t_ = std::vector<std::vector<float>>(kChunks);
    std::vector<std::vector<float>> best_prim_ = std::vector<std::vector<float>>(kChunks);
};

// Every chunk copies its share of 64 MB four times: about 10 ms a frame at one thread here.
class StreamFrame {
public:
    void operator()(tbb::task_arena& arena) {
        arena.execute([&] {
            tbb::parallel_for(0, kChunks, [&](int c) {
                const std::size_t at = static_cast<std::size_t>(c) * kChunkBytes;
                for (int pass = 0; pass < kPasses; ++pass) {
                    std::memcpy(to_.data() + at, from_.data() + at, kChunkBytes);
                }
            });
        });
        benchmark::DoNotOptimize(to_.data());
    }

private:
    static constexpr std::size_t kBytes = std::size_t{64} << 20, kChunkBytes = kBytes / kChunks;
    static constexpr int kPasses = 4;
    std::vector<char> from_ = std::vector<char>(kBytes, 1);  // touched here: no page faults
    std::vector<char> to_ = std::vector<char>(kBytes, 0);    // timed
};

// machine-speedup/: the frame at one thread and at the case's count in pairs.
template <typename Frame>
void BM_MachineSpeedup(benchmark::State& state) {
    const auto threads = static_cast<int>(state.range(0));
    const tbb::global_control limit(tbb::global_control::max_allowed_parallelism,
                                    static_cast<std::size_t>(threads));
    tbb::task_arena one(1), many(threads);
    Frame frame;
    frame(one), frame(many);  // untimed warm-up: TBB's start-up
    time_frame_pairs(state, [&] { frame(one); }, [&] { frame(many); });
    state.counters["threads"] = threads;
}

// machine-cpus/: the frame at one thread on each CPU alone (per_cpu_frames.h).
template <typename Frame>
void BM_MachineCpus(benchmark::State& state) {
    const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    tbb::task_arena one(1);  // runs on the calling thread
    Frame frame;
    time_frames_per_cpu(state, [&] { frame(one); });
}

}  // namespace

void register_machine_ceiling(int cores) {
    using Case = void (*)(benchmark::State&);
    struct Probe {
        const char* name;
        Case speedup, cpus;
    };
    const Probe probes[] = {
        {"compute", BM_MachineSpeedup<ComputeFrame>, BM_MachineCpus<ComputeFrame>},
        {"leaf", BM_MachineSpeedup<LeafFrame>, BM_MachineCpus<LeafFrame>},
        {"stream", BM_MachineSpeedup<StreamFrame>, BM_MachineCpus<StreamFrame>}};
    for (const Probe& probe : probes) {
        benchmark::RegisterBenchmark(("machine-speedup/" + std::string(probe.name)).c_str(),
                                     probe.speedup)
            ->DenseRange(2, 2 * cores)
            ->ArgName("threads")
            ->Unit(benchmark::kMillisecond)
            ->UseManualTime()
            ->MinTime(1.0);
        benchmark::RegisterBenchmark(("machine-cpus/" + std::string(probe.name)).c_str(),
                                     probe.cpus)
            ->Unit(benchmark::kMillisecond)
            ->UseManualTime()
            ->MinTime(1.0);
    }
}

}  // namespace glint::bench
