#include <gtest/gtest.h>

#include <cmath>

#include "platform_linux/sim/sim_autopilot.hpp"

namespace kestrel::sim {
namespace {

using hal::AutopilotCommand;
using hal::FlightMode;

// A lockstep harness: the test's clock drives the simulated autopilot.
struct Harness {
    SimAutopilot ap{SimAutopilotConfig{}, Eigen::Vector3d(1.0, 2.0, 0.0), 0.0,
                    Timestamp::from_seconds(0.0)};
    Timestamp now = Timestamp::from_seconds(0.0);

    // Runs for `seconds` in 10 ms ticks, streaming `sp` at `rate_hz` if it is positive.
    void run(double seconds, const hal::Setpoint* sp = nullptr, double rate_hz = 0.0) {
        const Timestamp end = now + Duration::from_seconds(seconds);
        Timestamp next_sp = now;
        while (now < end) {
            now = now + Duration::from_ms(10);
            ap.step(now);
            if (sp != nullptr && rate_hz > 0.0 && now >= next_sp) {
                EXPECT_EQ(ap.send_setpoint(*sp), Status::kOk);
                next_sp = now + Duration::from_seconds(1.0 / rate_hz);
            }
        }
    }
    hal::VehicleState state() {
        hal::VehicleState s;
        EXPECT_TRUE(ap.poll_state(s));
        return s;
    }
    void take_off(double height) {
        ASSERT_EQ(ap.command(AutopilotCommand::kArm), Status::kOk);
        ASSERT_EQ(ap.command(AutopilotCommand::kTakeoff, height), Status::kOk);
        run(height / 1.0 + 3.0);
    }
};

hal::Setpoint setpoint_at(const Eigen::Vector3d& p) {
    hal::Setpoint sp;
    sp.position = p;
    return sp;
}

TEST(SimAutopilot, StartsDisarmedOnTheGroundAndReportsAtTheStateRate) {
    Harness h;
    h.run(0.1);
    hal::VehicleState s = h.state();
    EXPECT_FALSE(s.armed);
    EXPECT_EQ(s.mode, FlightMode::kHold);
    EXPECT_EQ(s.position, Eigen::Vector3d(1.0, 2.0, 0.0));
    EXPECT_EQ(s.stamp, Timestamp::from_seconds(0.1));
    EXPECT_FALSE(h.ap.poll_state(s)) << "nothing new until the next state";
    h.run(0.01);
    EXPECT_TRUE(h.ap.poll_state(s));
    EXPECT_TRUE(h.ap.health().connected);
    // Ten states and one heartbeat per 100 ms... the start's frames included.
    EXPECT_EQ(h.ap.health().frames_received, 12u + 1u);
}

TEST(SimAutopilot, TakeoffClimbsToTheHeightAndHolds) {
    Harness h;
    EXPECT_EQ(h.ap.command(AutopilotCommand::kTakeoff, 2.0), Status::kInfeasible) << "disarmed";
    EXPECT_EQ(h.ap.command(AutopilotCommand::kArm), Status::kOk);
    EXPECT_EQ(h.ap.command(AutopilotCommand::kTakeoff, -1.0), Status::kInvalidArgument);
    EXPECT_EQ(h.ap.command(AutopilotCommand::kTakeoff, 2.0), Status::kOk);
    h.run(1.0);
    EXPECT_GT(h.ap.vehicle().position().z(), 0.5);
    EXPECT_LT(h.ap.vehicle().position().z(), 1.5) << "climbs at the takeoff speed";
    h.run(4.0);
    const hal::VehicleState s = h.state();
    EXPECT_TRUE(s.armed);
    EXPECT_EQ(s.mode, FlightMode::kHold);
    EXPECT_NEAR(s.position.z(), 2.0, 0.05);
    EXPECT_NEAR(s.position.x(), 1.0, 0.02);
    EXPECT_NEAR(s.position.y(), 2.0, 0.02);
    EXPECT_EQ(h.ap.command(AutopilotCommand::kDisarm), Status::kInfeasible) << "in the air";
}

TEST(SimAutopilot, OffboardIsRefusedWithoutAStreamAndFliesTheSetpointsWithOne) {
    Harness h;
    h.take_off(1.5);
    EXPECT_EQ(h.ap.command(AutopilotCommand::kEnterOffboard), Status::kInfeasible);
    const hal::Setpoint sp = setpoint_at(Eigen::Vector3d(3.0, 2.0, 1.5));
    h.run(0.3, &sp, 20.0);
    EXPECT_EQ(h.ap.command(AutopilotCommand::kEnterOffboard), Status::kInfeasible)
        << "streaming for only 0.3 s";
    h.run(0.3, &sp, 20.0);
    EXPECT_EQ(h.ap.command(AutopilotCommand::kEnterOffboard), Status::kOk);
    h.run(6.0, &sp, 20.0);
    const hal::VehicleState s = h.state();
    EXPECT_EQ(s.mode, FlightMode::kOffboard);
    EXPECT_LT((s.position - sp.position).norm(), 0.05);
}

TEST(SimAutopilot, SlowStreamIsNotEnoughForOffboard) {
    Harness h;
    h.take_off(1.5);
    const hal::Setpoint sp = setpoint_at(Eigen::Vector3d(1.0, 2.0, 1.5));
    h.run(2.0, &sp, 1.5);  // gaps of 0.67 s
    EXPECT_EQ(h.ap.command(AutopilotCommand::kEnterOffboard), Status::kInfeasible);
}

TEST(SimAutopilot, FallsBackToHoldWhenTheStreamStops) {
    Harness h;
    h.take_off(1.5);
    hal::Setpoint sp = setpoint_at(Eigen::Vector3d(1.0, 2.0, 1.5));
    sp.velocity = Eigen::Vector3d(1.0, 0.0, 0.0);
    h.run(1.0, &sp, 50.0);
    ASSERT_EQ(h.ap.command(AutopilotCommand::kEnterOffboard), Status::kOk);
    h.run(0.4);
    EXPECT_EQ(h.ap.mode(), FlightMode::kOffboard) << "a 0.4 s gap is tolerated";
    h.run(0.2);
    EXPECT_EQ(h.ap.mode(), FlightMode::kHold);
    h.run(3.0);
    EXPECT_LT(h.ap.vehicle().velocity().norm(), 0.05) << "hovering";
    EXPECT_EQ(h.state().mode, FlightMode::kHold);
}

TEST(SimAutopilot, HoldHoversInPlace) {
    Harness h;
    h.take_off(1.5);
    const hal::Setpoint sp = setpoint_at(Eigen::Vector3d(4.0, 2.0, 1.5));
    h.run(1.0, &sp, 50.0);
    ASSERT_EQ(h.ap.command(AutopilotCommand::kEnterOffboard), Status::kOk);
    h.run(1.0, &sp, 50.0);
    ASSERT_EQ(h.ap.command(AutopilotCommand::kHold), Status::kOk);
    const Eigen::Vector3d at_hold = h.ap.vehicle().position();
    h.run(4.0, &sp, 50.0);  // setpoints are ignored outside offboard
    EXPECT_EQ(h.ap.mode(), FlightMode::kHold);
    EXPECT_LT((h.ap.vehicle().position() - at_hold).norm(), 0.6) << "stops near where it was";
    EXPECT_LT(h.ap.vehicle().velocity().norm(), 0.05);
}

TEST(SimAutopilot, LandDescendsAndDisarmsOnTheGround) {
    Harness h;
    h.take_off(2.0);
    ASSERT_EQ(h.ap.command(AutopilotCommand::kLand), Status::kOk);
    h.run(1.0);
    EXPECT_EQ(h.ap.mode(), FlightMode::kLand);
    EXPECT_TRUE(h.ap.armed());
    EXPECT_NEAR(h.ap.vehicle().velocity().z(), -0.7, 0.1);
    h.run(4.0);
    const hal::VehicleState s = h.state();
    EXPECT_FALSE(s.armed);
    EXPECT_EQ(s.mode, FlightMode::kLand);
    EXPECT_NEAR(s.position.z(), 0.0, 1e-9);
    EXPECT_NEAR(s.position.x(), 1.0, 0.05);
    EXPECT_EQ(h.ap.command(AutopilotCommand::kArm), Status::kOk) << "can fly again";
}

TEST(SimAutopilot, PilotOverrideReportsManualAndHolds) {
    Harness h;
    h.take_off(1.5);
    const hal::Setpoint sp = setpoint_at(Eigen::Vector3d(4.0, 2.0, 1.5));
    h.run(1.0, &sp, 50.0);
    ASSERT_EQ(h.ap.command(AutopilotCommand::kEnterOffboard), Status::kOk);
    h.run(0.5, &sp, 50.0);
    h.ap.simulate_pilot_override();
    h.run(5.0, &sp, 50.0);
    const hal::VehicleState s = h.state();
    EXPECT_EQ(s.mode, FlightMode::kManual);
    EXPECT_LT(h.ap.vehicle().velocity().norm(), 0.05);
    EXPECT_LT(h.ap.vehicle().position().x(), 3.5) << "setpoints no longer flown";
}

TEST(SimAutopilot, EstimatorResetShiftsReportedPositionAndSetpointFrame) {
    Harness h;
    h.take_off(1.5);
    const Eigen::Vector3d truth = h.ap.vehicle().position();
    const hal::VehicleState before = h.state();
    const Eigen::Vector3d offset(5.0, -3.0, 0.0);
    h.ap.simulate_estimator_reset(offset);
    h.run(0.05);
    const hal::VehicleState after = h.state();
    EXPECT_NE(after.reset_counter, before.reset_counter);
    EXPECT_LT((after.position - (truth + offset)).norm(), 0.02);
    // Setpoints are read in the reported frame: holding the reported position keeps the vehicle.
    const hal::Setpoint sp = setpoint_at(after.position);
    h.run(1.0, &sp, 50.0);
    ASSERT_EQ(h.ap.command(AutopilotCommand::kEnterOffboard), Status::kOk);
    h.run(2.0, &sp, 50.0);
    EXPECT_LT((h.ap.vehicle().position() - truth).norm(), 0.05);
}

TEST(SimAutopilot, LinkLossSilencesTheLinkThenRecovers) {
    Harness h;
    h.take_off(1.5);
    const hal::Setpoint sp = setpoint_at(Eigen::Vector3d(1.0, 2.0, 1.5));
    h.run(1.0, &sp, 50.0);
    ASSERT_EQ(h.ap.command(AutopilotCommand::kEnterOffboard), Status::kOk);
    hal::VehicleState s;
    while (h.ap.poll_state(s)) {
    }
    h.ap.simulate_link_loss(Duration::from_seconds(2.0));
    EXPECT_EQ(h.ap.command(AutopilotCommand::kHold), Status::kNotReady);
    h.run(1.0, &sp, 50.0);  // setpoints are lost too
    EXPECT_FALSE(h.ap.poll_state(s));
    EXPECT_FALSE(h.ap.health().connected);
    EXPECT_EQ(h.ap.mode(), FlightMode::kHold) << "offboard loss failsafe";
    EXPECT_GT(h.ap.health().frames_dropped, 0u);
    h.run(1.5);
    EXPECT_TRUE(h.ap.poll_state(s));
    EXPECT_TRUE(h.ap.health().connected);
    EXPECT_EQ(h.ap.command(AutopilotCommand::kHold), Status::kOk);
}

TEST(SimAutopilot, RejectsNonFiniteSetpoints) {
    Harness h;
    hal::Setpoint sp;
    sp.velocity.x() = NAN;
    EXPECT_EQ(h.ap.send_setpoint(sp), Status::kNotFinite);
    EXPECT_EQ(h.ap.setpoints_received(), 0u);
}

}  // namespace
}  // namespace kestrel::sim
