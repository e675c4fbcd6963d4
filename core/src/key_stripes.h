#pragma once
// Locks over the rays' hit keys, one for each stripe of kStripeRays consecutive ray ids, so
// that a leaf lowers its keys with plain loads and stores while it holds their stripes'
// locks, instead of a compare-and-swap for each key (dacrt_parallel.cpp).
//
// Why: a compare-and-swap is a locked instruction, which the core waits for before it goes
// on, where it overlaps plain loads and stores with the work around them. Where tasks run
// in parallel, a leaf lowered a key with one for each ray that found a candidate: 418,000 a
// 2-thread frame of the full dragon's primary rays, where one thread uses none. A leaf's
// rays are in the order of their ids (every filter keeps its rays in order), so a leaf
// takes each stripe's lock once for all of its rays in that stripe: a few locked
// instructions a leaf instead of one a ray. Two tasks wait for each other only when their
// leaves lower keys of one stripe at the same moment (docs/tracer.md, "Key stripes").

#include <immintrin.h>

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <thread>

namespace glint {

class KeyStripes {
public:
    static constexpr std::size_t kStripeRays = 4096;

    /// Locks for the keys of `rays` rays, all free; call only while no task runs.
    void reset(std::size_t rays) {
        const std::size_t stripes = (rays + kStripeRays - 1) / kStripeRays;
        if (stripes > capacity_) {
            locks_ = std::make_unique<Lock[]>(stripes);
            capacity_ = stripes;
        }
    }

    /// One task's hold on at most one stripe at a time, released when it goes out of scope.
    class Holder {
    public:
        explicit Holder(KeyStripes& stripes) : stripes_(stripes) {}
        ~Holder() { release(); }
        Holder(const Holder&) = delete;
        Holder& operator=(const Holder&) = delete;

        /// Holds the stripe of ray `id`, releasing the one held before if it is another.
        void hold_stripe_of(std::uint32_t id) {
            const std::size_t stripe = id / kStripeRays;
            if (stripe == held_) return;
            release();
            stripes_.locks_[stripe].lock();
            held_ = stripe;
        }

    private:
        void release() {
            if (held_ != kNone) stripes_.locks_[held_].unlock();
            held_ = kNone;
        }

        static constexpr std::size_t kNone = ~std::size_t{0};
        KeyStripes& stripes_;
        std::size_t held_ = kNone;
    };

private:
    // A lock to a cache line: stripes that two threads hold at once share no line.
    struct alignas(64) Lock {
        std::atomic<bool> held{false};

        void lock() {
            for (int spins = 0; held.exchange(true, std::memory_order_acquire);) {
                while (held.load(std::memory_order_relaxed)) {
                    if (++spins < kSpinsBeforeYield) {
                        _mm_pause();
                    } else {
                        std::this_thread::yield();  // more threads than cores: let it run
                    }
                }
            }
        }
        void unlock() { held.store(false, std::memory_order_release); }
    };
    static constexpr int kSpinsBeforeYield = 256;

    std::unique_ptr<Lock[]> locks_;
    std::size_t capacity_ = 0;
};

}  // namespace glint
