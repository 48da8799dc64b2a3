#include <gtest/gtest.h>

#include <cmath>

#include "platform_linux/sim/target_motion.hpp"

namespace kestrel::sim {
namespace {

using Scenario = TargetScenario;
constexpr const auto& kScenarios = kTargetScenarios;

TEST(TargetMotion, RespectsSpeedAndAccelerationBoundsWithContinuousVelocity) {
    for (const Scenario& s : kScenarios) {
        TargetMotionConfig config;
        config.mean_speed = s.mean_speed;
        config.max_speed = s.max_speed;
        const auto samples = TargetMotion::generate(config, 42, 600.0);
        double max_accel = 0.0, max_speed = 0.0;
        for (std::size_t i = 1; i < samples.size(); ++i) {
            const double dt = samples[i].t - samples[i - 1].t;
            const double accel = (samples[i].velocity - samples[i - 1].velocity).norm() / dt;
            max_accel = std::max(max_accel, accel);
            max_speed = std::max(max_speed, samples[i].velocity.norm());
            // Continuous velocity: one step never changes it by more than a_max * dt.
            ASSERT_LE(accel, config.max_accel + 1e-9) << s.name << " at " << samples[i].t;
            ASSERT_EQ(samples[i].position.z(), config.height);
        }
        EXPECT_LE(max_speed, s.max_speed + 1e-12) << s.name;
        EXPECT_GT(max_speed, 0.95 * s.max_speed) << s.name << ": sprints should reach the max";
        EXPECT_GT(max_accel, 0.5 * config.max_accel) << s.name;
    }
}

TEST(TargetMotion, LongRunMeanSpeedIsNearTheConfiguredMean) {
    for (const Scenario& s : kScenarios) {
        TargetMotionConfig config;
        config.mean_speed = s.mean_speed;
        config.max_speed = s.max_speed;
        double sum = 0.0;
        std::size_t count = 0;
        for (std::uint64_t seed = 1; seed <= 10; ++seed) {
            for (const TargetSample& sample : TargetMotion::generate(config, seed, 120.0)) {
                sum += sample.velocity.norm();
                ++count;
            }
        }
        const double mean = sum / static_cast<double>(count);
        EXPECT_NEAR(mean, s.mean_speed, 0.1 * s.mean_speed) << s.name;
    }
}

TEST(TargetMotion, StopsHappen) {
    TargetMotionConfig config;
    const auto samples = TargetMotion::generate(config, 7, 600.0);
    std::size_t still = 0;
    for (const TargetSample& sample : samples) still += sample.velocity.norm() < 0.05 ? 1 : 0;
    EXPECT_GT(still, samples.size() / 100) << "the target should sometimes stand still";
}

TEST(TargetMotion, SameSeedSamePathDifferentSeedDifferentPath) {
    const TargetMotionConfig config;
    const auto a = TargetMotion::generate(config, 5, 30.0);
    const auto b = TargetMotion::generate(config, 5, 30.0);
    const auto c = TargetMotion::generate(config, 6, 30.0);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
        ASSERT_EQ(a[i].position.x(), b[i].position.x());
        ASSERT_EQ(a[i].position.y(), b[i].position.y());
    }
    EXPECT_GT((a.back().position - c.back().position).norm(), 1.0);
}

TEST(TargetMotion, StaysNearTheArena) {
    TargetMotionConfig config;
    config.arena_half_size = 8.0;
    const auto samples = TargetMotion::generate(config, 11, 600.0);
    for (const TargetSample& sample : samples) {
        // Turning back takes a few metres at most at these speeds and accelerations.
        ASSERT_LT(std::fabs(sample.position.x()), 12.0) << sample.t;
        ASSERT_LT(std::fabs(sample.position.y()), 12.0) << sample.t;
    }
}

}  // namespace
}  // namespace kestrel::sim
