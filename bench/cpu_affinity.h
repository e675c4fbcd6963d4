#pragma once
// The calling thread's CPUs, for the cases that pin it: one CPU at a time
// (per_cpu_frames.h) or two threads on two CPUs (line_transfer.cpp).

#include <pthread.h>
#include <sched.h>

#include <optional>
#include <vector>

namespace glint::bench {

/// The calling thread's affinity, to restore afterwards; nullopt if it cannot be read.
inline std::optional<cpu_set_t> thread_affinity() {
    cpu_set_t set;
    if (pthread_getaffinity_np(pthread_self(), sizeof set, &set) != 0) return std::nullopt;
    return set;
}

/// The CPUs of `set`, in order.
inline std::vector<int> cpus_of(const cpu_set_t& set) {
    std::vector<int> cpus;
    for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu) {
        if (CPU_ISSET(cpu, &set)) cpus.push_back(cpu);
    }
    return cpus;
}

/// Sets the calling thread's affinity to `set`; false if the system refuses.
inline bool set_thread_affinity(const cpu_set_t& set) {
    return pthread_setaffinity_np(pthread_self(), sizeof set, &set) == 0;
}

/// Pins the calling thread to `cpu` alone; false if the system refuses.
inline bool pin_to_cpu(int cpu) {
    cpu_set_t only;
    CPU_ZERO(&only);
    CPU_SET(cpu, &only);
    return set_thread_affinity(only);
}

}  // namespace glint::bench
