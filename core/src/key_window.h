#pragma once
// A window in which one task lowers the rays' hit keys with no lock, instead of under
// their stripes' locks (key_stripes.h, dacrt_parallel.cpp). Every other task asks the
// window to close before it writes a key, and waits until it has.
//
// Why: the parallel tracer's root often splits off a leaf that nearly every ray tests (a
// room's large triangles, which the midpoint split isolates), and that leaf lowers a key
// for nearly every ray, while the other thread splits the rest of the scene, which writes
// no key. With a compare-and-swap a key (before key stripes), perf put most of the full
// dragon's 2-thread primary frame's extra time in that leaf's; with stripes, the window
// still pays (docs/tracer.md, "Key windows" and "Key stripes"). In a window the leaf runs
// as at one thread until the other thread reaches its first leaf.
//
// A window opens only while no other task can be writing keys (just before the fork that
// starts its owner and the other child's tasks): a task in the middle of lowering its keys
// would not see it open.

#include <immintrin.h>

#include <atomic>
#include <thread>

namespace glint {

class KeyWindow {
public:
    /// Readies the window for one task, its owner: call only while no other task can be
    /// writing a key (before the fork that starts the owner and the others).
    void open() { state_.store(kReady, std::memory_order_relaxed); }

    /// The owner's hold on the window, from its start to its end (or an exception's), so
    /// that no other task can wait on a window that nobody will close.
    class Owner {
    public:
        /// Takes the window, unless another task wrote a key first (and so closed it).
        explicit Owner(KeyWindow& window) : window_(window), held_(window.take()) {}
        ~Owner() {
            if (held_) window_.state_.store(kClosed, std::memory_order_release);
        }
        Owner(const Owner&) = delete;
        Owner& operator=(const Owner&) = delete;

        /// Between batches of key writes: whether the owner may go on writing keys plainly.
        /// When another task has asked, the window closes here and this returns false from
        /// then on: the owner's plain stores so far happen before the asking task's writes.
        bool plain() {
            if (held_ && window_.state_.load(std::memory_order_relaxed) == kCloseAsked) {
                window_.state_.store(kClosed, std::memory_order_release);
                held_ = false;
            }
            return held_;
        }

    private:
        KeyWindow& window_;
        bool held_;
    };

    /// Any task but the owner, before it writes a key: returns when the window is closed. A
    /// window the owner has not taken yet closes at once; one it holds, when the owner next
    /// checks (between batches of a few thousand rays: microseconds, once a window).
    void wait_until_closed() {
        int state = state_.load(std::memory_order_acquire);
        if (state == kClosed) return;
        if (state == kReady &&
            state_.compare_exchange_strong(state, kClosed, std::memory_order_acq_rel)) {
            return;
        }
        if (state == kHeld) {
            state_.compare_exchange_strong(state, kCloseAsked, std::memory_order_acq_rel);
        }
        for (int spins = 0; state_.load(std::memory_order_acquire) != kClosed; ++spins) {
            if (spins < kSpinsBeforeYield) {
                _mm_pause();
            } else {
                std::this_thread::yield();  // more threads than cores: let the owner run
            }
        }
    }

private:
    static constexpr int kClosed = 0, kReady = 1, kHeld = 2, kCloseAsked = 3;
    static constexpr int kSpinsBeforeYield = 256;

    bool take() {
        int ready = kReady;
        return state_.compare_exchange_strong(ready, kHeld, std::memory_order_acquire,
                                              std::memory_order_relaxed);
    }

    std::atomic<int> state_{kClosed};
};

}  // namespace glint
