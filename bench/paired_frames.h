#pragma once
// Times two ways of doing the same frame in turn (two thread counts, or two builds of the
// tracer): every iteration runs both, alternating which goes first, so that a slow spell of
// the machine falls on both (on these shared machines a spell shorter than a frame pair
// still falls on one). Each timed frame follows an untimed one of its own side: a frame
// right after the other side's pays for waking the workers, which slept through it, and for
// caches full of the other side's data, and a renderer's consecutive frames do not. On the
// full dragon here that was 3-11% of a 2-thread frame and 1-5% of a 1-thread one (medians of
// 8 rounds of 5 frames a side).

#include <benchmark/benchmark.h>

#include <chrono>
#include <optional>

#include "line_transfer.h"

namespace glint::bench {

/// Each side's timed seconds, summed over the iterations.
struct PairedSeconds {
    double first = 0, second = 0;
};

/// Runs the benchmark loop over frame pairs: `first()` and `second()` each run twice an
/// iteration, timed the second time, the side that goes first alternating. The iteration's
/// manual time is the timed `second` frame (the case must use UseManualTime).
template <typename First, typename Second>
PairedSeconds time_pairs(benchmark::State& state, First&& first, Second&& second) {
    const auto seconds_of = [](auto&& frame) {
        const auto start = std::chrono::steady_clock::now();
        frame();
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    };
    PairedSeconds total;
    bool first_first = true;
    for (auto _ : state) {
        double this_first = 0, this_second = 0;
        const auto run_first = [&] {
            first();
            this_first = seconds_of(first);
        };
        const auto run_second = [&] {
            second();
            this_second = seconds_of(second);
        };
        if (first_first) {
            run_first();
            run_second();
        } else {
            run_second();
            run_first();
        }
        total.first += this_first;
        total.second += this_second;
        state.SetIterationTime(this_second);
        first_first = !first_first;
    }
    return total;
}

/// Sets counter `first_ms` to the first side's mean timed frame in milliseconds,
/// `second_ms` to the second's, and `ratio` to the first side's total over the second's;
/// and, where the machine has two CPUs to pin to, `round_trip_ns` to a cache line's round
/// trip between them right after the frames (line_transfer.h): the spell they ran in, which
/// can change within a run.
inline void set_pair_counters(benchmark::State& state, const PairedSeconds& seconds,
                              const char* first_ms, const char* second_ms, const char* ratio) {
    const auto iterations = static_cast<double>(state.iterations());
    state.counters[first_ms] = 1e3 * seconds.first / iterations;
    state.counters[second_ms] = 1e3 * seconds.second / iterations;
    state.counters[ratio] = seconds.first / seconds.second;
    constexpr int kTrips = 5000;  // 0.3-2 ms here
    if (const std::optional<double> trip = line_round_trip_ns(kTrips)) {
        state.counters["round_trip_ns"] = *trip;
    }
}

/// time_pairs for thread scaling: `one()` is the 1-thread frame and `many()` the frame at
/// the case's thread count. Sets the counters ms_1_thread, ms_threads and speedup (the
/// timed 1-thread frames' total over the others').
template <typename One, typename Many>
void time_frame_pairs(benchmark::State& state, One&& one, Many&& many) {
    set_pair_counters(state, time_pairs(state, one, many), "ms_1_thread", "ms_threads",
                      "speedup");
}

}  // namespace glint::bench
