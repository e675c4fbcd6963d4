#pragma once
// What a glint_bench run's JSON says about its machine, beside Google Benchmark's own
// context (CPU count, clock, caches): the CPU's model name with its family and model
// numbers, and the SIMD instruction sets Glint finds on it. Results from different hosts
// are not comparable (docs/performance.md and its history have three), so a JSON file must
// say which host it came from.

namespace glint::bench {

/// Adds cpu_model, glint_isa (what --isa auto picks) and glint_isas_supported to the
/// context of every report of this process. Call before RunSpecifiedBenchmarks.
void add_machine_context();

}  // namespace glint::bench
