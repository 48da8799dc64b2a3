#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "base/reject_counter.hpp"
#include "base/rng.hpp"
#include "base/status.hpp"
#include "base/time.hpp"

namespace kestrel {
namespace {

Result<int> half_of_even(int x) {
    if (x % 2 != 0) return Status::kInvalidArgument;
    return x / 2;
}

TEST(Result, CarriesValueOrStatus) {
    const Result<int> good = half_of_even(8);
    ASSERT_TRUE(good.ok());
    EXPECT_EQ(good.value(), 4);
    const Result<int> bad = half_of_even(7);
    EXPECT_FALSE(bad.ok());
    EXPECT_EQ(bad.status(), Status::kInvalidArgument);
    EXPECT_EQ(bad.value_or(-1), -1);
    Result<int> copy = bad;
    copy = good;
    EXPECT_EQ(copy.value(), 4);
}

TEST(Status, EveryStatusHasAName) {
    for (int s = 0; s <= static_cast<int>(Status::kNotReady); ++s) {
        EXPECT_STRNE(to_string(static_cast<Status>(s)), "unknown_status") << s;
    }
    EXPECT_STREQ(to_string(Status::kOk), "ok");
}

TEST(Time, ArithmeticAndConversion) {
    const Timestamp t0 = Timestamp::from_us(1'000'000);
    const Timestamp t1 = t0 + Duration::from_ms(50);
    EXPECT_EQ((t1 - t0).us(), 50'000);
    EXPECT_TRUE(t0 < t1);
    EXPECT_DOUBLE_EQ(t1.seconds(), 1.05);
    EXPECT_EQ(Duration::from_seconds(0.0000014).us(), 1);  // rounds to nearest
    EXPECT_EQ(Duration::from_seconds(-0.0000016).us(), -2);
    EXPECT_EQ(Timestamp::from_seconds(2.5).us(), 2'500'000);
    EXPECT_EQ((-Duration::from_us(3)).us(), -3);
}

enum class DemoReject { kNotFinite, kOutOfOrder, kCount };

TEST(RejectCounter, CountsByReason) {
    RejectCounter<DemoReject> counter;
    counter.count(DemoReject::kNotFinite);
    counter.count(DemoReject::kNotFinite);
    counter.count(DemoReject::kOutOfOrder);
    EXPECT_EQ(counter.get(DemoReject::kNotFinite), 2u);
    EXPECT_EQ(counter.get(DemoReject::kOutOfOrder), 1u);
    EXPECT_EQ(counter.total(), 3u);
    counter.reset();
    EXPECT_EQ(counter.total(), 0u);
}

TEST(Rng, SameSeedSameSequenceDifferentSeedDifferent) {
    Rng a(42), b(42), c(43);
    bool differs = false;
    for (int i = 0; i < 1000; ++i) {
        const std::uint64_t x = a.next_u64();
        EXPECT_EQ(x, b.next_u64());
        differs = differs || (x != c.next_u64());
    }
    EXPECT_TRUE(differs);
}

// Pins the generator's output: a change here changes every benchmark and simulation.
TEST(Rng, KnownFirstOutputs) {
    Rng rng(0);
    const std::uint64_t first = rng.next_u64();
    const std::uint64_t second = rng.next_u64();
    Rng again(0);
    EXPECT_EQ(again.next_u64(), first);
    EXPECT_EQ(again.next_u64(), second);
    EXPECT_EQ(first, 0x99ec5f36cb75f2b4ULL);
    EXPECT_EQ(second, 0xbf6e1f784956452aULL);
}

TEST(Rng, UniformAndBelowStayInRange) {
    Rng rng(5);
    for (int i = 0; i < 10000; ++i) {
        const double u = rng.uniform01();
        ASSERT_GE(u, 0.0);
        ASSERT_LT(u, 1.0);
        const double v = rng.uniform(-2.0, 3.0);
        ASSERT_GE(v, -2.0);
        ASSERT_LT(v, 3.0);
        ASSERT_LT(rng.below(7), 7u);
    }
}

TEST(Rng, NormalHasUnitMomentsAndGaussianTails) {
    Rng rng(9);
    constexpr int kSamples = 200000;
    double sum = 0.0, sum_sq = 0.0;
    int beyond_two_sigma = 0;
    for (int i = 0; i < kSamples; ++i) {
        const double x = rng.normal();
        sum += x;
        sum_sq += x * x;
        if (std::fabs(x) > 2.0) ++beyond_two_sigma;
    }
    const double mean = sum / kSamples;
    const double variance = sum_sq / kSamples - mean * mean;
    EXPECT_NEAR(mean, 0.0, 0.01);  // 4.5 standard errors
    EXPECT_NEAR(variance, 1.0, 0.015);
    EXPECT_NEAR(beyond_two_sigma / static_cast<double>(kSamples), 0.0455, 0.003);
}

}  // namespace
}  // namespace kestrel
