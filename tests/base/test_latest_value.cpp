#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <thread>

#include "base/latest_value.hpp"

namespace kestrel {
namespace {

struct Pair {
    std::uint64_t a = 0;
    std::uint64_t b = 0;  // always 3 a when published
};

TEST(LatestValue, TheReaderTakesOnlyTheNewestAndKeepsItUntilANewerOne) {
    LatestValue<Pair> v;
    EXPECT_FALSE(v.take());
    EXPECT_EQ(v.front().a, 0u);
    for (std::uint64_t i = 1; i <= 3; ++i) {
        v.back() = Pair{i, 3 * i};
        v.publish();
    }
    ASSERT_TRUE(v.take());
    EXPECT_EQ(v.front().a, 3u) << "the two older values were overwritten";
    EXPECT_FALSE(v.take()) << "nothing newer";
    EXPECT_EQ(v.front().a, 3u);
    v.back() = Pair{4, 12};
    v.publish();
    ASSERT_TRUE(v.take());
    EXPECT_EQ(v.front().b, 12u);
    EXPECT_EQ(v.published(), 4u);
    EXPECT_EQ(v.taken(), 2u);
}

// Two threads: every value the reader takes is whole (never half of one publication and half of
// another) and never older than the one before.
TEST(LatestValue, AReaderThreadSeesOnlyWholeValuesInOrderThreaded) {
    LatestValue<Pair> v;
    constexpr std::uint64_t kValues = 200000;
    std::atomic<bool> done{false};
    std::thread writer([&]() {
        for (std::uint64_t i = 1; i <= kValues; ++i) {
            v.back() = Pair{i, 3 * i};
            v.publish();
        }
        done.store(true);
    });
    std::uint64_t last = 0, torn = 0, backwards = 0;
    for (;;) {
        const bool finished = done.load();  // read before the take: nothing comes after it
        if (v.take()) {
            const Pair p = v.front();
            torn += p.b != 3 * p.a;
            backwards += p.a < last;
            last = p.a;
        } else if (finished) {
            break;
        }
    }
    writer.join();
    EXPECT_EQ(torn, 0u);
    EXPECT_EQ(backwards, 0u);
    EXPECT_EQ(v.front().a, kValues) << "the last value is the one left";
}

}  // namespace
}  // namespace kestrel
