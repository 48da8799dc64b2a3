#include <gtest/gtest.h>

#include "alloc_guard.hpp"
#include "base/static_vector.hpp"

namespace kestrel {
namespace {

// Counts live instances so the tests can see constructors and destructors pair up.
struct Tracked {
    static int live;
    int value = 0;
    Tracked() { ++live; }
    explicit Tracked(int v) : value(v) { ++live; }
    Tracked(const Tracked& o) : value(o.value) { ++live; }
    Tracked& operator=(const Tracked& o) = default;
    ~Tracked() { --live; }
};
int Tracked::live = 0;

int sum(const IVector<int>& v) {
    int s = 0;
    for (int x : v) s += x;
    return s;
}

TEST(StaticVector, StartsEmptyWithItsCapacity) {
    StaticVector<int, 4> v;
    EXPECT_TRUE(v.empty());
    EXPECT_FALSE(v.full());
    EXPECT_EQ(v.size(), 0u);
    EXPECT_EQ(v.capacity(), 4u);
    EXPECT_EQ(v.begin(), v.end());
}

TEST(StaticVector, PushUntilFullThenRefuses) {
    StaticVector<int, 3> v;
    EXPECT_TRUE(v.push_back(1));
    EXPECT_TRUE(v.push_back(2));
    EXPECT_TRUE(v.push_back(3));
    EXPECT_TRUE(v.full());
    EXPECT_FALSE(v.push_back(4));
    EXPECT_EQ(v.size(), 3u);
    EXPECT_EQ(v.back(), 3);
    EXPECT_EQ(sum(v), 6);
}

TEST(StaticVector, EraseKeepsOrderAndPopEmpties) {
    StaticVector<int, 5> v;
    for (int i = 0; i < 5; ++i) ASSERT_TRUE(v.push_back(i));
    v.erase(1);
    ASSERT_EQ(v.size(), 4u);
    EXPECT_EQ(v[0], 0);
    EXPECT_EQ(v[1], 2);
    EXPECT_EQ(v[3], 4);
    while (!v.empty()) v.pop_back();
    EXPECT_TRUE(v.empty());
}

TEST(StaticVector, ResizeRespectsCapacity) {
    StaticVector<int, 4> v;
    EXPECT_TRUE(v.resize(3, 7));
    EXPECT_EQ(sum(v), 21);
    EXPECT_FALSE(v.resize(5));
    EXPECT_EQ(v.size(), 3u);
    EXPECT_TRUE(v.resize(1));
    EXPECT_EQ(v.size(), 1u);
}

TEST(StaticVector, ConstructsAndDestroysElementsExactlyOnce) {
    Tracked::live = 0;
    {
        StaticVector<Tracked, 8> v;
        EXPECT_EQ(Tracked::live, 0);  // storage is raw until used
        ASSERT_TRUE(v.emplace_back(1));
        ASSERT_TRUE(v.emplace_back(2));
        StaticVector<Tracked, 8> copy(v);
        EXPECT_EQ(Tracked::live, 4);
        EXPECT_EQ(copy[1].value, 2);
        copy.clear();
        EXPECT_EQ(Tracked::live, 2);
    }
    EXPECT_EQ(Tracked::live, 0);
}

TEST(StaticVector, CopyPointsAtItsOwnStorage) {
    StaticVector<int, 4> a;
    ASSERT_TRUE(a.push_back(5));
    StaticVector<int, 4> b = a;
    b[0] = 9;
    EXPECT_EQ(a[0], 5);
    EXPECT_EQ(b[0], 9);
    EXPECT_NE(a.data(), b.data());
}

TEST(StaticVector, NeverTouchesTheHeap) {
    test::NoHeapScope guard("StaticVector");
    StaticVector<double, 256> v;
    for (int round = 0; round < 100; ++round) {
        v.clear();
        while (v.push_back(1.0)) {
        }
    }
    EXPECT_EQ(v.size(), 256u);
}

}  // namespace
}  // namespace kestrel
