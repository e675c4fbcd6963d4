#pragma once
// How long a cache line takes to go from one CPU to another and back (machine-transfer/).
// The tracer's threads share one hit key per ray, and a key one thread wrote last must come
// over before the other can lower it. On these virtual machines that round trip takes three
// to five times as long in some spells as in others (the two virtual CPUs on farther or
// nearer host cores, it seems), and the tracer's 2-thread frames slow down with it, while
// the machine's own frames of machine-speedup/, which share nothing, do not. The spell can
// change within a run, so the paired cases measure it too, each after its own frames.

#include <optional>

namespace glint::bench {

/// The mean round trip in nanoseconds of `trips` hand-overs of one cache line between the
/// calling thread and a partner, pinned to the process's first two CPUs (the calling
/// thread's affinity is restored afterwards); nullopt with fewer than two CPUs or where
/// pinning is refused.
std::optional<double> line_round_trip_ns(int trips);

/// Registers machine-transfer/round-trip, which needs two CPUs (it reports an error with
/// fewer).
void register_line_transfer();

}  // namespace glint::bench
