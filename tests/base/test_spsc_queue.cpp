#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "base/spsc_queue.hpp"

namespace kestrel {
namespace {

TEST(SpscQueue, KeepsOrderAndCountsDropsWhenFull) {
    SpscQueue<int, 4> queue;
    for (int i = 0; i < 4; ++i) EXPECT_TRUE(queue.push(i));
    EXPECT_FALSE(queue.push(99));
    EXPECT_FALSE(queue.push(100));
    EXPECT_EQ(queue.dropped(), 2u);
    EXPECT_EQ(queue.size(), 4u);
    int value = -1;
    for (int i = 0; i < 4; ++i) {
        ASSERT_TRUE(queue.pop(value));
        EXPECT_EQ(value, i);  // the oldest stay, the refused newest are lost
    }
    EXPECT_FALSE(queue.pop(value));
    // Wrapping around the slots keeps order.
    for (int round = 0; round < 10; ++round) {
        EXPECT_TRUE(queue.push(round));
        EXPECT_TRUE(queue.pop(value));
        EXPECT_EQ(value, round);
    }
}

TEST(SpscQueue, TwoThreadsSeeEveryValueInOrderThreaded) {
    SpscQueue<std::uint64_t, 16> queue;
    constexpr std::uint64_t kCount = 20000;
    std::thread producer([&] {
        for (std::uint64_t i = 0; i < kCount; ++i) {
            while (!queue.push(i)) std::this_thread::yield();
        }
    });
    std::uint64_t expected = 0;
    std::uint64_t value = 0;
    while (expected < kCount) {
        if (queue.pop(value)) {
            ASSERT_EQ(value, expected);
            ++expected;
        } else {
            std::this_thread::yield();
        }
    }
    producer.join();
    EXPECT_FALSE(queue.pop(value));
}

TEST(SpscQueue, TwoThreadsWithDropsLoseOnlyWhatWasCountedThreaded) {
    SpscQueue<std::uint64_t, 8> queue;
    constexpr std::uint64_t kCount = 20000;
    std::atomic<bool> done{false};
    std::uint64_t refused = 0;
    std::thread producer([&] {
        for (std::uint64_t i = 0; i < kCount; ++i) {
            if (!queue.push(i)) ++refused;  // no retry: a camera never waits for the core
        }
        done = true;
    });
    std::uint64_t received = 0;
    std::uint64_t last = 0;
    std::uint64_t value = 0;
    bool first = true;
    while (!done || queue.size() > 0) {
        if (queue.pop(value)) {
            if (!first) {
                EXPECT_GT(value, last);
            }
            first = false;
            last = value;
            ++received;
        }
    }
    producer.join();
    EXPECT_EQ(refused, queue.dropped());
    EXPECT_EQ(received + queue.dropped(), kCount);
}

}  // namespace
}  // namespace kestrel
