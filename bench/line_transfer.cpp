// machine-transfer/round-trip: two threads, pinned to the process's first two CPUs, hand a
// counter on its own cache line back and forth; the time of one hand-over and back is the
// round trip (counter round_trip_ns, and the manual time of kTrips of them).

#include "line_transfer.h"

#include <benchmark/benchmark.h>
#include <immintrin.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <thread>
#include <vector>

#include "cpu_affinity.h"

namespace glint::bench {
namespace {

constexpr int kTrips = 100'000;  // 6-35 ms an iteration here

// The line handed over: the calling thread writes odd values, the partner answers with the
// next.
struct alignas(64) HandedLine {
    std::atomic<std::uint64_t> value{0};
};

void BM_LineRoundTrip(benchmark::State& state) {
    double nanoseconds = 0;
    for (auto _ : state) {
        const std::optional<double> trip = line_round_trip_ns(kTrips);
        if (!trip) {
            state.SkipWithError("needs two CPUs to pin two threads to");
            return;
        }
        nanoseconds += *trip;
        state.SetIterationTime(*trip * kTrips * 1e-9);
    }
    if (state.iterations() > 0) {
        state.counters["round_trip_ns"] = nanoseconds / static_cast<double>(state.iterations());
    }
}

}  // namespace

std::optional<double> line_round_trip_ns(int trips) {
    const std::optional<cpu_set_t> allowed = thread_affinity();
    if (!allowed) return std::nullopt;
    const std::vector<int> cpus = cpus_of(*allowed);
    if (cpus.size() < 2 || !pin_to_cpu(cpus[0])) {
        set_thread_affinity(*allowed);
        return std::nullopt;
    }
    HandedLine line;
    std::atomic<bool> stop{false};
    std::atomic<bool> partner_pinned{true};
    std::thread partner([&] {
        if (!pin_to_cpu(cpus[1])) partner_pinned = false;
        std::uint64_t answered = 0;
        while (!stop.load(std::memory_order_relaxed)) {
            const std::uint64_t v = line.value.load(std::memory_order_acquire);
            if (v % 2 == 1 && v != answered) {
                answered = v;
                line.value.store(v + 1, std::memory_order_release);
            } else {
                _mm_pause();
            }
        }
    });
    // One untimed trip first: the partner has started and sits on its CPU.
    std::uint64_t next = 1;
    const auto trip = [&] {
        line.value.store(next, std::memory_order_release);
        while (line.value.load(std::memory_order_acquire) != next + 1) _mm_pause();
        next += 2;
    };
    trip();
    const auto start = std::chrono::steady_clock::now();
    for (int i = 0; i < trips; ++i) trip();
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    stop = true;
    partner.join();
    set_thread_affinity(*allowed);
    if (!partner_pinned || trips <= 0) return std::nullopt;
    return 1e9 * seconds / trips;
}

void register_line_transfer() {
    benchmark::RegisterBenchmark("machine-transfer/round-trip", BM_LineRoundTrip)
        ->Unit(benchmark::kMillisecond)
        ->UseManualTime()
        ->MinTime(0.5);
}

}  // namespace glint::bench
