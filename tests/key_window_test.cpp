// The key window's protocol (core/src/key_window.h): while its owner holds it, a task that
// wants to write keys waits; the owner sees the request between batches and closes it; a
// window the owner has not taken closes at once; an owner that ends closes its window.

#include <gtest/gtest.h>

#include <atomic>
#include <optional>
#include <stdexcept>
#include <thread>

#include "key_window.h"

namespace glint {
namespace {

TEST(KeyWindow, ClosedWindowLetsWritersThrough) {
    KeyWindow window;
    window.wait_until_closed();  // returns: no window was opened
    KeyWindow::Owner owner(window);
    EXPECT_FALSE(owner.plain());
}

TEST(KeyWindow, WriterFirstClosesAnUntakenWindow) {
    KeyWindow window;
    window.open();
    window.wait_until_closed();  // the owner has not started: closes at once
    KeyWindow::Owner owner(window);
    EXPECT_FALSE(owner.plain());
}

TEST(KeyWindow, WriterWaitsUntilTheOwnerCloses) {
    KeyWindow window;
    window.open();
    std::optional<KeyWindow::Owner> owner(std::in_place, window);
    ASSERT_TRUE(owner->plain());
    std::atomic<bool> writer_through{false};
    std::thread writer([&] {
        window.wait_until_closed();
        writer_through.store(true);
    });
    constexpr int kMostBatches = 1'000'000;  // the writer asks within microseconds
    int batches = 0;
    bool plain = true;
    while (batches < kMostBatches && (plain = owner->plain())) {
        if (writer_through.load()) {  // the owner still writes plainly
            ADD_FAILURE() << "a writer got through an open window, batch " << batches;
            break;
        }
        ++batches;
        std::this_thread::yield();
    }
    EXPECT_FALSE(plain) << "the writer never asked the window to close";
    EXPECT_FALSE(owner->plain());  // closed for good
    owner.reset();                 // (lets the writer through if it never asked)
    writer.join();
    EXPECT_TRUE(writer_through.load());
}

TEST(KeyWindow, OwnerThatEndsLetsWritersThrough) {
    KeyWindow window;
    window.open();
    {
        KeyWindow::Owner owner(window);
        EXPECT_TRUE(owner.plain());  // nobody asked
    }
    window.wait_until_closed();  // returns at once
    // A later window starts afresh.
    window.open();
    KeyWindow::Owner owner(window);
    EXPECT_TRUE(owner.plain());
}

// An owner that leaves by an exception closes its window too, so that no writer waits on
// it for ever.
TEST(KeyWindow, OwnerLeftByAnExceptionCloses) {
    KeyWindow window;
    window.open();
    try {
        KeyWindow::Owner owner(window);
        ASSERT_TRUE(owner.plain());
        throw std::runtime_error("a leaf ran out of memory");
    } catch (const std::runtime_error&) {
    }
    std::thread writer([&] { window.wait_until_closed(); });
    writer.join();  // would hang if the window stayed open
}

}  // namespace
}  // namespace glint
