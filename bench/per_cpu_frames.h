#pragma once
// Times one frame at one thread on each CPU alone, the calling thread pinned to it in turn.
// On these virtual machines one CPU can run slower than another for minutes (its host core
// busy with another guest, it seems; the guest sees no steal time), and a 1-thread frame's
// time then depends on which CPU the benchmark's thread happens to sit on, while N threads
// can give at most the CPUs' speeds summed over the fastest one's.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "cpu_affinity.h"

namespace glint::bench {

/// Runs the benchmark loop: every iteration runs `frame()` (which must run on the calling
/// thread: a 1-thread arena's execute does) on each CPU the process may use, untimed and
/// then timed. The manual time is the CPUs' mean (the case must use UseManualTime); sets
/// the counters ms_cpu<i> for each CPU and spread, the slowest one's time over the
/// fastest's. The thread's affinity is restored at the end.
template <typename Frame>
void time_frames_per_cpu(benchmark::State& state, Frame&& frame) {
    const std::optional<cpu_set_t> allowed = thread_affinity();
    if (!allowed) {
        state.SkipWithError("pthread_getaffinity_np failed");
        return;
    }
    const std::vector<int> cpus = cpus_of(*allowed);
    std::vector<double> seconds(cpus.size(), 0.0);
    for (auto _ : state) {
        double total = 0;
        for (std::size_t i = 0; i < cpus.size(); ++i) {
            if (!pin_to_cpu(cpus[i])) {
                set_thread_affinity(*allowed);
                state.SkipWithError("pthread_setaffinity_np failed");
                return;
            }
            frame();  // untimed: the first frame on a CPU pays for the move
            const auto start = std::chrono::steady_clock::now();
            frame();
            const double s =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            seconds[i] += s;
            total += s;
        }
        state.SetIterationTime(total / static_cast<double>(cpus.size()));
    }
    set_thread_affinity(*allowed);
    if (state.iterations() == 0) return;
    const auto iterations = static_cast<double>(state.iterations());
    for (std::size_t i = 0; i < cpus.size(); ++i) {
        state.counters["ms_cpu" + std::to_string(cpus[i])] = 1e3 * seconds[i] / iterations;
    }
    const auto [fastest, slowest] = std::minmax_element(seconds.begin(), seconds.end());
    state.counters["spread"] = *slowest / *fastest;
}

}  // namespace glint::bench
