#include "kernel_cases.h"

#include <benchmark/benchmark.h>

#include <chrono>
#include <cstddef>
#include <cstring>
#include <string>
#include <vector>

#include "filter_case.h"
#include "leaf_case.h"
#include "simd/kernels.h"

namespace glint::bench {
namespace {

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

}  // namespace

void register_kernel_cases(Isa isa) {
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
}

}  // namespace glint::bench
