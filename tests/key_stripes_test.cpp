// The key stripes (core/src/key_stripes.h): a stripe's holder excludes every other, so that
// keys lowered with plain loads and stores under their stripes' locks lose no write; a
// holder lets go of a stripe when it moves to another, and when it goes out of scope.

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <stdexcept>
#include <thread>

#include "key_stripes.h"

namespace glint {
namespace {

// Two threads add to a count per stripe with a plain load and store, under the stripe's
// lock, switching stripes at every step, for 50 ms (many scheduler ticks, should the two
// share a CPU): no addition is lost. Without the locks, a thread that loads a count, then
// stores it after the other's addition, loses that addition, as it would lose a nearer
// hit's key.
TEST(KeyStripes, HoldingAStripeExcludesEveryOtherHolder) {
    KeyStripes stripes;
    stripes.reset(2 * KeyStripes::kStripeRays);
    std::atomic<std::uint64_t> counts[2] = {0, 0};
    std::atomic<bool> stop{false};
    std::uint64_t added[2][2] = {};  // by thread, by stripe
    const auto add = [&](int thread) {
        KeyStripes::Holder holder(stripes);
        for (std::uint32_t step = 0; !stop.load(std::memory_order_relaxed); ++step) {
            const std::uint32_t stripe = step % 2;
            holder.hold_stripe_of(stripe * std::uint32_t{KeyStripes::kStripeRays} + step % 7);
            counts[stripe].store(counts[stripe].load(std::memory_order_relaxed) + 1,
                                 std::memory_order_relaxed);
            ++added[thread][stripe];
        }
    };
    std::thread first(add, 0), second(add, 1);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    stop.store(true);
    first.join();
    second.join();
    for (int stripe = 0; stripe < 2; ++stripe) {
        EXPECT_EQ(counts[stripe].load(), added[0][stripe] + added[1][stripe])
            << "stripe " << stripe;
    }
}

// A holder that moves on to the next stripe releases the one before: another thread takes
// it meanwhile (this would hang if it did not).
TEST(KeyStripes, HolderReleasesTheStripeItLeaves) {
    KeyStripes stripes;
    stripes.reset(2 * KeyStripes::kStripeRays);
    KeyStripes::Holder first(stripes);
    first.hold_stripe_of(0);
    first.hold_stripe_of(KeyStripes::kStripeRays);  // the second stripe: lets go of the first
    first.hold_stripe_of(KeyStripes::kStripeRays + 1);  // the same stripe: keeps it
    std::thread other([&] {
        KeyStripes::Holder second(stripes);
        second.hold_stripe_of(KeyStripes::kStripeRays - 1);
    });
    other.join();
}

// A holder that goes out of scope, by an exception too, releases its stripe.
TEST(KeyStripes, HolderLeftByAnExceptionReleases) {
    KeyStripes stripes;
    stripes.reset(1);
    try {
        KeyStripes::Holder holder(stripes);
        holder.hold_stripe_of(0);
        throw std::runtime_error("a leaf ran out of memory");
    } catch (const std::runtime_error&) {
    }
    std::thread other([&] {
        KeyStripes::Holder holder(stripes);
        holder.hold_stripe_of(0);  // would hang if the stripe stayed held
    });
    other.join();
}

}  // namespace
}  // namespace glint
