#pragma once
// A window in which one task lowers the rays' hit keys with plain stores instead of
// compare-and-swaps (dacrt_parallel.cpp). Every other task asks the window to close before
// it writes a key, and waits until it has.
//
// Why: a compare-and-swap is a locked instruction, and the core waits for it; a plain load
// and store do not stall the core, and the core overlaps them. The parallel tracer's root
// often splits off a leaf that every ray tests (a room's large triangles, which the midpoint
// split isolates), and that leaf lowers a key for nearly every ray: on the full dragon's
// 921,600 primary rays it took 2.3 times as long at two threads, with compare-and-swaps, as
// at one, with plain stores, while the other thread split the rest of the scene (which
// writes no key). In a window it runs at the one-thread speed until the other thread
// reaches its first leaf.
//
// Only a task that runs while no other task can write keys may open a window (at the fork
// that starts the other child): a task that already writes keys with compare-and-swaps
// would not see it open.

#include <immintrin.h>

#include <atomic>
#include <thread>

namespace glint {

class KeyWindow {
public:
    /// Opens the window for the task that runs next on this thread: call only while no other
    /// task can be writing a key (the fork that starts another task orders this before it).
    void open() { state_.store(kOpen, std::memory_order_relaxed); }

    /// The owner, between batches of key writes: whether it may go on writing keys plainly.
    /// When another task has asked, the window closes here and this returns false: the
    /// owner's plain stores so far happen before the asking task's writes.
    bool owner_keeps_open() {
        if (state_.load(std::memory_order_relaxed) != kCloseAsked) return true;
        state_.store(kClosed, std::memory_order_release);
        return false;
    }

    /// The owner, when done, if the window is still open.
    void owner_closes() { state_.store(kClosed, std::memory_order_release); }

    /// Any task but the owner, before it writes a key: returns when the window is closed,
    /// asking the owner to close it if it is open. The owner checks between batches of a few
    /// thousand rays, so the wait is microseconds, and at most once a window.
    void wait_until_closed() {
        if (state_.load(std::memory_order_acquire) == kClosed) return;
        int open = kOpen;
        state_.compare_exchange_strong(open, kCloseAsked, std::memory_order_acq_rel);
        for (int spins = 0; state_.load(std::memory_order_acquire) != kClosed; ++spins) {
            if (spins < kSpinsBeforeYield) {
                _mm_pause();
            } else {
                std::this_thread::yield();  // more threads than cores: let the owner run
            }
        }
    }

private:
    static constexpr int kClosed = 0, kOpen = 1, kCloseAsked = 2;
    static constexpr int kSpinsBeforeYield = 256;
    std::atomic<int> state_{kClosed};
};

}  // namespace glint
