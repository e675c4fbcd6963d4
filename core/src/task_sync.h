#pragma once
// The fork-join primitives the tracer uses, over oneTBB.
//
// ThreadSanitizer cannot see the happens-before edges inside Debian's uninstrumented libtbb,
// so every hand-over of data from a parent task to its children and back looks like a race.
// Suppressing libtbb by name would also hide real races in our own lambdas (they run on
// libtbb's stack). Instead, in TSan builds these wrappers state the edges TBB guarantees:
// the parent releases before its children start, each child releases when it ends, and the
// parent acquires after the join. Races between children that run concurrently are still
// reported. Outside TSan they are plain TBB calls.

#include <cstddef>

#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#if defined(__SANITIZE_THREAD__)
#include <sanitizer/tsan_interface.h>
#define GLINT_TSAN_RELEASE(addr) __tsan_release(addr)
#define GLINT_TSAN_ACQUIRE(addr) __tsan_acquire(addr)
#else
#define GLINT_TSAN_RELEASE(addr) ((void)(addr))
#define GLINT_TSAN_ACQUIRE(addr) ((void)(addr))
#endif

namespace glint {

/// Runs a and b, possibly in parallel, and returns when both are done.
template <typename A, typename B>
void fork_join(A&& a, B&& b) {
    char fork = 0, join_a = 0, join_b = 0;
    GLINT_TSAN_RELEASE(&fork);
    tbb::parallel_invoke(
        [&] {
            GLINT_TSAN_ACQUIRE(&fork);
            a();
            GLINT_TSAN_RELEASE(&join_a);
        },
        [&] {
            GLINT_TSAN_ACQUIRE(&fork);
            b();
            GLINT_TSAN_RELEASE(&join_b);
        });
    GLINT_TSAN_ACQUIRE(&join_a);
    GLINT_TSAN_ACQUIRE(&join_b);
}

/// Calls body(i) for every i in [0, n), possibly in parallel; each index must touch its own
/// data only.
template <typename Body>
void parallel_for_index(std::size_t n, Body&& body, std::size_t grain = 1024) {
    char fork = 0, join = 0;
    GLINT_TSAN_RELEASE(&fork);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, grain),
                      [&](const tbb::blocked_range<std::size_t>& range) {
                          GLINT_TSAN_ACQUIRE(&fork);
                          for (std::size_t i = range.begin(); i != range.end(); ++i) body(i);
                          GLINT_TSAN_RELEASE(&join);
                      });
    GLINT_TSAN_ACQUIRE(&join);
}

}  // namespace glint
