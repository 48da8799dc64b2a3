#include <gtest/gtest.h>

#include <cmath>

#include "math/constants.hpp"
#include "tracker/yaw_planner.hpp"

namespace kestrel::tracker {
namespace {

using kestrel::math::kPi;

TEST(YawPlanner, WrapsAnglesIntoOneTurn) {
    EXPECT_NEAR(wrap_angle(3.0 * kPi), kPi, 1e-12);
    EXPECT_NEAR(wrap_angle(-kPi), kPi, 1e-12);
    EXPECT_NEAR(wrap_angle(0.5), 0.5, 1e-15);
    EXPECT_NEAR(wrap_angle(-7.0), -7.0 + 2.0 * kPi, 1e-12);
    EXPECT_EQ(wrap_angle(std::nan("")), 0.0);
}

TEST(YawPlanner, HeadingKeepsTheFallbackWhenHovering) {
    EXPECT_NEAR(heading_of(0.0, 2.0, 1.0, 0.2), kPi / 2.0, 1e-12);
    EXPECT_EQ(heading_of(0.05, 0.05, 1.0, 0.2), 1.0);
}

// Turning to a heading: rate and acceleration limits hold at every step, the planner takes the
// short way round (across +-pi), and it settles on the wanted heading without overshoot.
TEST(YawPlanner, ReachesTheHeadingWithinRateAndAccelerationLimits) {
    const double max_rate = 1.5, max_accel = 3.0, dt = 0.02;
    YawPlanner planner(max_rate, max_accel);
    planner.reset(3.0);
    const double wanted = -3.0;  // 0.28 rad away through +-pi, not 6 rad the other way
    double previous_rate = 0.0;
    double previous_error = std::fabs(wrap_angle(wanted - planner.yaw()));
    for (int i = 0; i < 200; ++i) {
        planner.step(wanted, dt);
        EXPECT_LE(std::fabs(planner.rate()), max_rate + 1e-12);
        EXPECT_LE(std::fabs(planner.rate() - previous_rate), max_accel * dt + 1e-9) << i;
        const double error = std::fabs(wrap_angle(wanted - planner.yaw()));
        EXPECT_LE(error, previous_error + 1e-12) << "no overshoot";
        previous_error = error;
        previous_rate = planner.rate();
    }
    EXPECT_NEAR(wrap_angle(planner.yaw() - wanted), 0.0, 1e-9);
}

TEST(YawPlanner, LongTurnReachesFullRate) {
    YawPlanner planner(1.0, 2.0);
    planner.reset(0.0);
    double peak = 0.0;
    for (int i = 0; i < 500; ++i) {
        planner.step(3.0, 0.01);
        peak = std::fmax(peak, std::fabs(planner.rate()));
    }
    EXPECT_NEAR(peak, 1.0, 1e-9);
    EXPECT_NEAR(planner.yaw(), 3.0, 1e-9);
}

}  // namespace
}  // namespace kestrel::tracker
