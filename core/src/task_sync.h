#pragma once
// The fork-join primitives the tracer uses: oneTBB, or plain threads under ThreadSanitizer.
//
// ThreadSanitizer cannot see the synchronisation inside Debian's uninstrumented libtbb, and
// TBB reuses task memory and stack slots across tasks, so a TSan build over TBB reports
// dozens of false races in TBB's inlined task code and in whatever of ours later lives at
// those addresses. Suppressing TBB by name would also hide real races in our own lambdas,
// which run on TBB's stack. So TSan builds (__SANITIZE_THREAD__) run the same fork-join
// structure on std::threads, whose creation and join TSan sees: a fork runs its second
// branch on a new thread while fewer than kTsanThreads forks are live, else inline. The
// children of a fork really run concurrently, so races between them are reported; every
// other build is plain TBB.

#include <cstddef>

#if defined(__SANITIZE_THREAD__)
#include <algorithm>
#include <atomic>
#include <exception>
#include <thread>
#include <vector>
#else
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <tbb/task_group.h>

#include <algorithm>
#endif

namespace glint {

#if defined(__SANITIZE_THREAD__)

namespace detail {
inline constexpr int kTsanThreads = 4;
inline std::atomic<int> tsan_live_forks{0};
}  // namespace detail

/// Runs a and b, possibly in parallel, and returns when both are done; a on the calling
/// thread.
template <typename A, typename B>
void fork_join(A&& a, B&& b) {
    if (detail::tsan_live_forks.fetch_add(1) >= detail::kTsanThreads) {
        detail::tsan_live_forks.fetch_sub(1);
        a();
        b();
        return;
    }
    std::exception_ptr b_error;
    {
        std::jthread other([&] {
            try {
                b();
            } catch (...) {
                b_error = std::current_exception();
            }
        });
        a();  // if a throws, the jthread joins before the exception leaves
    }
    detail::tsan_live_forks.fetch_sub(1);
    if (b_error) std::rethrow_exception(b_error);
}

/// Calls body(i) for every i in [0, n), possibly in parallel; each index must touch its own
/// data only.
template <typename Body>
void parallel_for_index(std::size_t n, Body&& body, std::size_t grain = 1024) {
    const std::size_t chunks = (n + grain - 1) / grain;
    std::atomic<std::size_t> next{0};
    const auto work = [&] {
        for (std::size_t c; (c = next.fetch_add(1)) < chunks;) {
            for (std::size_t i = c * grain, end = std::min(n, i + grain); i < end; ++i) body(i);
        }
    };
    {
        std::vector<std::jthread> helpers;
        for (std::size_t t = 1; t < std::min<std::size_t>(chunks, detail::kTsanThreads); ++t) {
            helpers.emplace_back(work);
        }
        work();
    }
}

/// How many threads may run the tasks of a fork at once.
inline int task_threads() { return detail::kTsanThreads; }

#else

/// Runs a and b, possibly in parallel, and returns when both are done. a starts at once on
/// the calling thread; b waits for another thread to take it, else runs here after a.
/// (tbb::parallel_invoke(a, b) runs b here first; a task group's order is its documented
/// one: run() offers the task to thieves, wait() runs what is left.)
template <typename A, typename B>
void fork_join(A&& a, B&& b) {
    tbb::task_group group;
    group.run(b);
    a();  // if a throws, the group's destructor cancels b and waits for it
    group.wait();
}

/// Calls body(i) for every i in [0, n), possibly in parallel; each index must touch its own
/// data only.
template <typename Body>
void parallel_for_index(std::size_t n, Body&& body, std::size_t grain = 1024) {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, grain),
                      [&](const tbb::blocked_range<std::size_t>& range) {
                          for (std::size_t i = range.begin(); i != range.end(); ++i) body(i);
                      });
}

/// How many threads may run the tasks of a fork at once: the calling arena's, within a
/// tbb::global_control's limit.
inline int task_threads() {
    const auto limit =
        tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism);
    return static_cast<int>(std::min<std::size_t>(
        static_cast<std::size_t>(tbb::this_task_arena::max_concurrency()), limit));
}

#endif

}  // namespace glint
