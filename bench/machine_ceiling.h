#pragma once
// What the machine itself gives at several threads, paired like dacrt-speedup/: the
// ceiling that the tracer's thread scaling is measured against (bench_main.cpp registers
// them as machine-speedup/compute and machine-speedup/stream).

namespace glint::bench {

/// Registers the cases for 2 to 2 x cores threads.
void register_machine_ceiling(int cores);

}  // namespace glint::bench
