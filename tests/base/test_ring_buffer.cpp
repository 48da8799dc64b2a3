#include <gtest/gtest.h>

#include "base/ring_buffer.hpp"

namespace kestrel {
namespace {

TEST(RingBuffer, FifoOrderAcrossWrapAround) {
    RingBuffer<int, 3> r;
    EXPECT_TRUE(r.empty());
    ASSERT_TRUE(r.push(1));
    ASSERT_TRUE(r.push(2));
    r.pop_front();
    ASSERT_TRUE(r.push(3));
    ASSERT_TRUE(r.push(4));  // wraps
    EXPECT_TRUE(r.full());
    EXPECT_EQ(r[0], 2);
    EXPECT_EQ(r[1], 3);
    EXPECT_EQ(r[2], 4);
    EXPECT_EQ(r.front(), 2);
    EXPECT_EQ(r.back(), 4);
}

TEST(RingBuffer, PushRefusesWhenFull) {
    RingBuffer<int, 2> r;
    ASSERT_TRUE(r.push(1));
    ASSERT_TRUE(r.push(2));
    EXPECT_FALSE(r.push(3));
    EXPECT_EQ(r.front(), 1);
    EXPECT_EQ(r.size(), 2u);
}

TEST(RingBuffer, PushOverwriteDropsOldest) {
    RingBuffer<int, 3> r;
    for (int i = 0; i < 3; ++i) EXPECT_FALSE(r.push_overwrite(i));
    EXPECT_TRUE(r.push_overwrite(3));
    EXPECT_TRUE(r.push_overwrite(4));
    EXPECT_EQ(r.size(), 3u);
    EXPECT_EQ(r[0], 2);
    EXPECT_EQ(r[2], 4);
}

TEST(RingBuffer, PopBackAndClear) {
    RingBuffer<int, 4> r;
    for (int i = 0; i < 4; ++i) ASSERT_TRUE(r.push(i));
    r.pop_back();
    EXPECT_EQ(r.back(), 2);
    r.clear();
    EXPECT_TRUE(r.empty());
    ASSERT_TRUE(r.push(9));
    EXPECT_EQ(r.front(), 9);
}

TEST(RingBuffer, CapacityOne) {
    RingBuffer<int, 1> r;
    EXPECT_FALSE(r.push_overwrite(1));
    EXPECT_TRUE(r.push_overwrite(2));
    EXPECT_EQ(r.front(), 2);
    EXPECT_EQ(r.back(), 2);
}

}  // namespace
}  // namespace kestrel
