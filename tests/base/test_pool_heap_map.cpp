#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <map>
#include <vector>

#include "alloc_guard.hpp"
#include "base/bounded_heap.hpp"
#include "base/fixed_hash_map.hpp"
#include "base/object_pool.hpp"
#include "base/rng.hpp"

namespace kestrel {
namespace {

TEST(ObjectPool, AcquiresUntilExhaustedThenReportsInvalid) {
    ObjectPool<int, 3> pool;
    const auto a = pool.acquire();
    const auto b = pool.acquire();
    const auto c = pool.acquire();
    EXPECT_EQ(a, 0u);  // ascending after reset: deterministic node numbering
    EXPECT_EQ(b, 1u);
    EXPECT_EQ(c, 2u);
    EXPECT_EQ(pool.acquire(), (ObjectPool<int, 3>::kInvalid));
    EXPECT_EQ(pool.available(), 0u);
    pool.release(b);
    EXPECT_EQ(pool.acquire(), b);
    EXPECT_EQ(pool.high_water(), 3u);
}

TEST(ObjectPool, AcquiredObjectsAreReset) {
    ObjectPool<int, 2> pool;
    const auto a = pool.acquire();
    pool[a] = 42;
    pool.release(a);
    EXPECT_EQ(pool[pool.acquire()], 0);
}

TEST(ObjectPool, ResetReleasesEverything) {
    ObjectPool<int, 4> pool;
    for (int i = 0; i < 4; ++i) (void)pool.acquire();
    pool.reset();
    EXPECT_EQ(pool.in_use(), 0u);
    EXPECT_FALSE(pool.is_in_use(0));
    EXPECT_EQ(pool.acquire(), 0u);
}

TEST(BoundedHeap, PopsInOrderAndRefusesWhenFull) {
    BoundedHeap<int, 8> heap;
    const int values[] = {5, 3, 8, 1, 9, 2, 7, 4};
    for (int v : values) ASSERT_TRUE(heap.push(v));
    EXPECT_FALSE(heap.push(0));
    EXPECT_EQ(heap.top(), 1);
    int previous = -1;
    while (!heap.empty()) {
        const int v = heap.pop();
        EXPECT_GE(v, previous);
        previous = v;
    }
}

TEST(BoundedHeap, MatchesSortOnRandomInput) {
    BoundedHeap<std::uint64_t, 1024> heap;
    Rng rng(7);
    std::vector<std::uint64_t> reference;
    for (int i = 0; i < 1000; ++i) {
        const std::uint64_t v = rng.below(100);  // many ties
        ASSERT_TRUE(heap.push(v));
        reference.push_back(v);
    }
    std::sort(reference.begin(), reference.end());
    for (std::uint64_t expected : reference) EXPECT_EQ(heap.pop(), expected);
}

struct ByCost {
    bool operator()(const std::pair<double, int>& a, const std::pair<double, int>& b) const {
        return a.first < b.first;
    }
};

TEST(BoundedHeap, CustomOrder) {
    BoundedHeap<std::pair<double, int>, 4, ByCost> heap;
    ASSERT_TRUE(heap.push({2.5, 1}));
    ASSERT_TRUE(heap.push({0.5, 2}));
    EXPECT_EQ(heap.pop().second, 2);
}

TEST(FixedHashMap, InsertFindOverwriteErase) {
    FixedHashMap<std::int64_t, int, 16> map;
    EXPECT_NE(map.insert(10, 1), nullptr);
    EXPECT_NE(map.insert(26, 2), nullptr);
    EXPECT_EQ(*map.find(10), 1);
    EXPECT_NE(map.insert(10, 3), nullptr);
    EXPECT_EQ(*map.find(10), 3);
    EXPECT_EQ(map.size(), 2u);
    EXPECT_TRUE(map.erase(10));
    EXPECT_FALSE(map.erase(10));
    EXPECT_EQ(map.find(10), nullptr);
    EXPECT_EQ(*map.find(26), 2);
}

TEST(FixedHashMap, RefusesNewKeysPastMaxLoadButStillOverwrites) {
    FixedHashMap<std::int64_t, int, 16> map;
    for (std::int64_t k = 0; k < static_cast<std::int64_t>(map.max_size()); ++k) {
        ASSERT_NE(map.insert(k, 0), nullptr);
    }
    EXPECT_EQ(map.insert(1000, 0), nullptr);
    EXPECT_NE(map.insert(3, 5), nullptr);
    EXPECT_EQ(*map.find(3), 5);
}

// Random inserts and erases against std::map: backward-shift deletion must never lose a key.
TEST(FixedHashMap, AgreesWithStdMapUnderChurn) {
    static FixedHashMap<std::int64_t, std::int64_t, 256> map;
    std::map<std::int64_t, std::int64_t> reference;
    Rng rng(11);
    for (int step = 0; step < 20000; ++step) {
        const auto key = static_cast<std::int64_t>(rng.below(400));
        if (rng.below(2) == 0) {
            if (map.insert(key, step) != nullptr) {
                reference[key] = step;
            } else {
                ASSERT_EQ(reference.count(key), 0u);
                ASSERT_EQ(reference.size(), map.max_size());
            }
        } else {
            ASSERT_EQ(map.erase(key), reference.erase(key) == 1);
        }
        ASSERT_EQ(map.size(), reference.size());
    }
    for (const auto& [key, value] : reference) {
        ASSERT_NE(map.find(key), nullptr);
        EXPECT_EQ(*map.find(key), value);
    }
    std::size_t visited = 0;
    map.for_each([&](std::int64_t, std::int64_t) { ++visited; });
    EXPECT_EQ(visited, reference.size());
}

TEST(Containers, SteadyStateUseAllocatesNothing) {
    static ObjectPool<int, 512> pool;
    static BoundedHeap<int, 512> heap;
    static FixedHashMap<std::int64_t, int, 1024> map;
    test::NoHeapScope guard("containers");
    for (int round = 0; round < 50; ++round) {
        pool.reset();
        heap.clear();
        map.clear();
        for (int i = 0; i < 500; ++i) {
            (void)pool.acquire();
            (void)heap.push(500 - i);
            (void)map.insert(i * 7919, i);
        }
        while (!heap.empty()) (void)heap.pop();
    }
}

}  // namespace
}  // namespace kestrel
