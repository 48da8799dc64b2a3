// State transitions of the tracking manager from scripted inputs, in a closed loop with a
// perfect fake autopilot (tracker_harness.hpp).
#include <gtest/gtest.h>

#include "tracker_harness.hpp"

namespace kestrel::tracker::test {
namespace {

using hal::AutopilotCommand;

// Takes off, waits for the target and tracks it for `seconds`.
void take_off_and_track(Harness& h, double seconds) {
    h.tracker().command_start_tracking();
    h.run(1.0);
    EXPECT_TRUE(h.vehicle().armed);
    EXPECT_EQ(h.vehicle().mode, hal::FlightMode::kOffboard);
    h.run(4.0);
    EXPECT_EQ(h.tracker().state(), TrackerState::kTracking);
    h.run(seconds);
}

TEST(TrackerStates, StaysIdleWithoutCommandAndSendsNothing) {
    Harness h;
    h.run(1.0);
    EXPECT_EQ(h.tracker().state(), TrackerState::kIdle);
    EXPECT_EQ(h.link().setpoints_sent(), 0u);
    EXPECT_EQ(h.link().commands_sent(), 0u);
}

TEST(TrackerStates, TakesOffThroughTheOffboardHandshakeAndTracks) {
    Harness h;
    // The target waits where it is until the vehicle is up, then walks away at 1 m/s.
    h.target = [](double t) { return Eigen::Vector3d(2.0 + std::max(0.0, t - 5.5), 0.0, 1.0); };
    h.detections_on = false;
    h.tracker().command_start_tracking();
    h.run(0.1);
    EXPECT_EQ(h.tracker().state(), TrackerState::kTakeoff);
    h.run(5.0);
    EXPECT_EQ(h.count_commands(AutopilotCommand::kArm), 1u);
    EXPECT_EQ(h.count_commands(AutopilotCommand::kEnterOffboard), 1u);
    EXPECT_EQ(h.tracker().state(), TrackerState::kWaitForTarget);
    EXPECT_NEAR(h.vehicle().position.z(), 1.5, 0.15);
    h.detections_on = true;
    h.run(1.0);
    EXPECT_EQ(h.tracker().state(), TrackerState::kTracking);
    h.run(8.0);
    EXPECT_EQ(h.tracker().state(), TrackerState::kTracking);
    const Eigen::Vector3d target = h.target(h.time());
    const double distance = (target - h.vehicle().position).head<2>().norm();
    EXPECT_LT(distance, 3.0);
    // Most of the 9 s of cycles at the board's plan rate commit a plan (100 at 20 Hz).
    EXPECT_GT(h.tracker().counters().plans_committed, 5u * TaskRates().plan_hz);
}

TEST(TrackerStates, LostBrieflyRelocatesAndReturnsToTracking) {
    Harness h;
    take_off_and_track(h, 3.0);
    h.detections_on = false;
    h.run(0.6);
    EXPECT_EQ(h.tracker().state(), TrackerState::kRelocating);
    h.run(0.5);
    EXPECT_EQ(h.tracker().state(), TrackerState::kRelocating);
    h.detections_on = true;
    h.run(0.3);
    EXPECT_EQ(h.tracker().state(), TrackerState::kTracking);
}

// Re-locating flies to where the target was last seen; unless told to end there at rest, it
// arrives moving on with the target's predicted velocity (walking at 1 m/s along x here).
TEST(TrackerStates, RelocatingArrivesAtRestOrMovingOnWithTheTarget) {
    for (const bool at_rest : {true, false}) {
        TrackerConfig config = test_config();
        config.relocate_end_at_rest = at_rest;
        Harness h(config);
        take_off_and_track(h, 3.0);
        h.detections_on = false;
        h.run(0.7);
        ASSERT_EQ(h.tracker().state(), TrackerState::kRelocating);
        const Eigen::Vector3d end_velocity = h.tracker().committed().planned_end_state().v;
        if (at_rest) {
            EXPECT_LT(end_velocity.norm(), 1e-6);
        } else {
            EXPECT_NEAR(end_velocity.x(), 1.0, 0.3);
            EXPECT_NEAR(end_velocity.y(), 0.0, 0.3);
        }
    }
}

TEST(TrackerStates, LostLongHoldsAndStops) {
    Harness h;
    take_off_and_track(h, 3.0);
    h.detections_on = false;
    h.run(6.0);
    EXPECT_EQ(h.tracker().state(), TrackerState::kHold);
    EXPECT_LT(h.vehicle().velocity.norm(), 1e-6);
    h.detections_on = true;  // keeps looking: found again
    h.run(0.5);
    EXPECT_EQ(h.tracker().state(), TrackerState::kTracking);
}

TEST(TrackerStates, PilotOverrideStopsCommandingUntilCommanded) {
    Harness h;
    take_off_and_track(h, 2.0);
    h.vehicle().mode = hal::FlightMode::kManual;  // the pilot flips the switch
    h.run(0.1);
    EXPECT_EQ(h.tracker().state(), TrackerState::kPilotControl);
    const std::uint64_t setpoints = h.link().setpoints_sent();
    const std::uint64_t commands = h.link().commands_sent();
    h.run(3.0);
    EXPECT_EQ(h.link().setpoints_sent(), setpoints);
    EXPECT_EQ(h.link().commands_sent(), commands);  // in particular no offboard request
    h.tracker().command_start_tracking();
    h.run(1.5);
    EXPECT_GT(h.count_commands(AutopilotCommand::kEnterOffboard), 1u);
    EXPECT_EQ(h.vehicle().mode, hal::FlightMode::kOffboard);
    EXPECT_EQ(h.tracker().state(), TrackerState::kTracking);
}

TEST(TrackerStates, LandCommandLandsAndEndsIdle) {
    Harness h;
    take_off_and_track(h, 1.0);
    h.tracker().command_land();
    h.run(0.1);
    EXPECT_EQ(h.tracker().state(), TrackerState::kLand);
    EXPECT_EQ(h.count_commands(AutopilotCommand::kLand), 1u);
    h.run(5.0);
    EXPECT_FALSE(h.vehicle().armed);
    EXPECT_EQ(h.tracker().state(), TrackerState::kIdle);
}

TEST(TrackerStates, StopTrackingHolds) {
    Harness h;
    take_off_and_track(h, 1.0);
    h.tracker().command_stop_tracking();
    h.run(3.0);
    EXPECT_EQ(h.tracker().state(), TrackerState::kHold);
    EXPECT_LT(h.vehicle().velocity.norm(), 1e-6);
}

TEST(TrackerStates, LinkLossHoldsThenLands) {
    Harness h;
    take_off_and_track(h, 1.0);
    h.link().set_health(hal::LinkHealth{false, Timestamp(), Timestamp(), 0, 0});
    h.run(0.2);
    EXPECT_EQ(h.tracker().state(), TrackerState::kHold);
    h.run(5.0);
    EXPECT_EQ(h.tracker().state(), TrackerState::kLand);
}

TEST(TrackerStates, LowBatteryLands) {
    Harness h;
    take_off_and_track(h, 1.0);
    h.vehicle().battery_remaining = 0.1;
    h.run(0.2);
    EXPECT_EQ(h.tracker().state(), TrackerState::kLand);
    EXPECT_EQ(h.tracker().status().reason, TransitionReason::kLowBattery);
}

TEST(TrackerStates, EstimatorResetReanchorsWithoutAJump) {
    Harness h;
    take_off_and_track(h, 2.0);
    const Eigen::Vector3d offset(3.0, -2.0, 0.0);
    hal::Setpoint before = h.link().setpoints().back();
    h.reset_offset = offset;
    // The target is seen in the vehicle's frame, so it moves with the new frame too.
    const auto old_target = h.target;
    h.target = [old_target, offset](double t) -> Eigen::Vector3d { return old_target(t) + offset; };
    h.run(0.02);
    const hal::Setpoint after = h.link().setpoints().back();
    // Continuous in the new frame: the step is the offset plus at most the flown distance (the
    // setpoint stream re-anchors at once, before the planning lane has seen the reset).
    EXPECT_LT((after.position - before.position - offset).norm(), 0.2);
    h.run(0.1);  // a planning task at any board's rates
    EXPECT_EQ(h.tracker().counters().estimator_resets, 1u);
    h.run(2.0);
    EXPECT_EQ(h.tracker().state(), TrackerState::kTracking);
}

}  // namespace
}  // namespace kestrel::tracker::test
