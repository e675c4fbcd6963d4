// The key window's protocol (core/src/key_window.h): while its owner holds it, a task that
// wants to write keys waits; the owner sees the request between batches and closes it; a
// window the owner has not taken closes at once.

#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "key_window.h"

namespace glint {
namespace {

TEST(KeyWindow, ClosedWindowLetsWritersThrough) {
    KeyWindow window;
    window.wait_until_closed();  // returns: no window was opened
    EXPECT_FALSE(window.owner_starts());
}

TEST(KeyWindow, WriterFirstClosesAnUntakenWindow) {
    KeyWindow window;
    window.open();
    window.wait_until_closed();  // the owner has not started: closes at once
    EXPECT_FALSE(window.owner_starts());
}

TEST(KeyWindow, WriterWaitsUntilTheOwnerCloses) {
    KeyWindow window;
    window.open();
    ASSERT_TRUE(window.owner_starts());
    std::atomic<bool> writer_through{false};
    std::thread writer([&] {
        window.wait_until_closed();
        writer_through.store(true);
    });
    constexpr int kMostBatches = 1'000'000;  // the writer asks within microseconds
    int batches = 0;
    bool open = true;
    while (batches < kMostBatches && (open = window.owner_keeps_open())) {
        if (writer_through.load()) {  // the owner still writes plainly
            ADD_FAILURE() << "a writer got through an open window, batch " << batches;
            break;
        }
        ++batches;
        std::this_thread::yield();
    }
    EXPECT_FALSE(open) << "the writer never asked the window to close";
    if (open) window.owner_closes();  // let the writer through, to join it
    writer.join();
    EXPECT_TRUE(writer_through.load());
}

TEST(KeyWindow, OwnerThatFinishesFirstLetsWritersThrough) {
    KeyWindow window;
    window.open();
    ASSERT_TRUE(window.owner_starts());
    EXPECT_TRUE(window.owner_keeps_open());  // nobody asked
    window.owner_closes();
    window.wait_until_closed();  // returns at once
    // A later window starts afresh.
    window.open();
    EXPECT_TRUE(window.owner_starts());
    window.owner_closes();
}

}  // namespace
}  // namespace glint
