#pragma once
// What the machine itself gives at several threads, paired like dacrt-speedup/: the
// ceiling that the tracer's thread scaling is measured against (machine-speedup/compute,
// /leaf and /stream), and what each of its CPUs gives alone (machine-cpus/, the same three).

namespace glint::bench {

/// Registers the paired cases for 2 to 2 x cores threads, and the per-CPU ones.
void register_machine_ceiling(int cores);

}  // namespace glint::bench
