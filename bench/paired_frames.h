#pragma once
// Times two ways of doing the same frame in turn, for thread scaling: every iteration runs
// both, alternating which goes first, so that a slow spell of the machine falls on both (on
// these shared machines a spell shorter than a frame pair still falls on one). Each timed
// frame follows an untimed one of its own side: a frame right after the other side's pays
// for waking the workers, which slept through it, and for caches full of the other side's
// data, and a renderer's consecutive frames do not. On the full dragon here that was 3-11%
// of a 2-thread frame and 1-5% of a 1-thread one (medians of 8 rounds of 5 frames a side).

#include <benchmark/benchmark.h>

#include <chrono>

namespace glint::bench {

/// Runs the benchmark loop over frame pairs: `one()` is the 1-thread frame and `many()` the
/// frame at the case's thread count, each run twice an iteration and timed the second
/// time. The iteration's manual time is the timed `many` frame (the case must use
/// UseManualTime); sets the counters ms_1_thread, ms_threads and speedup (the timed
/// 1-thread frames' total over the others').
template <typename One, typename Many>
void time_frame_pairs(benchmark::State& state, One&& one, Many&& many) {
    const auto seconds_of = [](auto&& frame) {
        const auto start = std::chrono::steady_clock::now();
        frame();
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    };
    double one_seconds = 0, many_seconds = 0;
    bool one_first = true;
    for (auto _ : state) {
        double this_one = 0, this_many = 0;
        const auto run_one = [&] {
            one();
            this_one = seconds_of(one);
        };
        const auto run_many = [&] {
            many();
            this_many = seconds_of(many);
        };
        if (one_first) {
            run_one();
            run_many();
        } else {
            run_many();
            run_one();
        }
        one_seconds += this_one;
        many_seconds += this_many;
        state.SetIterationTime(this_many);
        one_first = !one_first;
    }
    const auto iterations = static_cast<double>(state.iterations());
    state.counters["ms_1_thread"] = 1e3 * one_seconds / iterations;
    state.counters["ms_threads"] = 1e3 * many_seconds / iterations;
    state.counters["speedup"] = one_seconds / many_seconds;
}

}  // namespace glint::bench
