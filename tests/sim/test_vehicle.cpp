#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "math/constants.hpp"
#include "platform_linux/sim/vehicle.hpp"

namespace kestrel::sim {
namespace {

using kestrel::math::kPi;

// Armed and hovering at `p`, settled for a second.
Vehicle hovering(const VehicleParams& params, const Eigen::Vector3d& p) {
    Vehicle v(params, p, 0.0, Timestamp::from_seconds(0.0));
    v.set_armed(true);
    TrackingSetpoint sp;
    sp.position = p;
    v.set_setpoint(sp);
    v.advance_to(Timestamp::from_seconds(1.0));
    return v;
}

TEST(Vehicle, HoversInPlace) {
    Vehicle v = hovering(VehicleParams{}, Eigen::Vector3d(0, 0, 1.5));
    v.advance_to(Timestamp::from_seconds(3.0));
    EXPECT_LT((v.position() - Eigen::Vector3d(0, 0, 1.5)).norm(), 0.01);
    EXPECT_LT(v.velocity().norm(), 0.01);
    EXPECT_FALSE(v.landed());
}

TEST(Vehicle, HorizontalStepSettlesWithSmallOvershoot) {
    Vehicle v = hovering(VehicleParams{}, Eigen::Vector3d(0, 0, 1.5));
    TrackingSetpoint sp;
    sp.position = Eigen::Vector3d(2.0, 0.0, 1.5);
    v.set_setpoint(sp);
    double max_x = 0.0, max_z_error = 0.0;
    for (int i = 1; i <= 8 * 400; ++i) {
        v.step_once();
        max_x = std::max(max_x, v.position().x());
        max_z_error = std::max(max_z_error, std::fabs(v.position().z() - 1.5));
    }
    EXPECT_LT(max_x, 2.0 * 1.10) << "overshoot over 10 %";
    EXPECT_GT(max_x, 1.98);
    EXPECT_NEAR(v.position().x(), 2.0, 0.02);
    EXPECT_LT(v.velocity().norm(), 0.02);
    EXPECT_LT(max_z_error, 0.05) << "height held while moving sideways";
}

TEST(Vehicle, VerticalStepSettlesWithSmallOvershoot) {
    Vehicle v = hovering(VehicleParams{}, Eigen::Vector3d(0, 0, 1.0));
    TrackingSetpoint sp;
    sp.position = Eigen::Vector3d(0.0, 0.0, 2.0);
    v.set_setpoint(sp);
    double max_z = 0.0;
    for (int i = 1; i <= 6 * 400; ++i) {
        v.step_once();
        max_z = std::max(max_z, v.position().z());
    }
    EXPECT_LT(max_z, 2.0 + 0.1);
    EXPECT_NEAR(v.position().z(), 2.0, 0.01);
}

TEST(Vehicle, TiltThrustAndSpeedLimitsHold) {
    VehicleParams params;
    Vehicle v = hovering(params, Eigen::Vector3d(0, 0, 1.5));
    TrackingSetpoint sp;
    sp.position = Eigen::Vector3d(1000.0, 0.0, 1.5);
    sp.acceleration = Eigen::Vector3d(30.0, 0.0, 0.0);  // far beyond what it can do
    v.set_setpoint(sp);
    double max_tilt = 0.0, max_speed = 0.0, max_thrust = 0.0;
    for (int i = 1; i <= 6 * 400; ++i) {
        v.step_once();
        max_tilt = std::max(max_tilt, v.tilt());
        max_speed = std::max(max_speed, v.velocity().head<2>().norm());
        max_thrust = std::max(max_thrust, v.thrust_acceleration().norm());
    }
    EXPECT_LE(max_tilt, params.max_tilt_rad + 1e-9);
    EXPECT_GT(max_tilt, params.max_tilt_rad - 0.01) << "the limit is reached";
    EXPECT_LE(max_thrust, params.thrust_to_weight * params.gravity + 1e-9);
    // Without acceleration feed-forward the velocity setpoint limit holds the speed.
    sp.acceleration.setZero();
    v.set_setpoint(sp);
    for (int i = 1; i <= 10 * 400; ++i) v.step_once();
    EXPECT_LE(v.velocity().head<2>().norm(), params.v_max_xy + 0.05);
    EXPECT_GT(v.velocity().head<2>().norm(), params.v_max_xy - 0.5);
}

TEST(Vehicle, DragIsBalancedByThrustAndTrackingErrorVanishes) {
    VehicleParams params;
    Vehicle v = hovering(params, Eigen::Vector3d(0, 0, 1.5));
    const double speed = 3.0;
    double t = 0.0;
    for (int i = 1; i <= 15 * 400; ++i) {
        t += params.step.seconds();
        TrackingSetpoint sp;
        sp.position = Eigen::Vector3d(speed * t, 0.0, 1.5);
        sp.velocity = Eigen::Vector3d(speed, 0.0, 0.0);
        v.set_setpoint(sp);
        v.step_once();
    }
    const double drag = (params.drag_linear + params.drag_quadratic * speed) * speed;
    EXPECT_NEAR(v.velocity().x(), speed, 0.01);
    EXPECT_NEAR(v.thrust_acceleration().x(), drag, 0.02);
    EXPECT_LT(std::fabs(v.position().x() - speed * t), 0.05) << "the integrator removes the lag";
}

TEST(Vehicle, TracksACircleWithFeedForward) {
    VehicleParams params;
    const double radius = 3.0, omega = 1.0;  // 3 m/s, 3 m/s^2
    Vehicle v = hovering(params, Eigen::Vector3d(radius, 0, 1.5));
    double t = 0.0, worst = 0.0;
    // Starting from rest the velocity integrator winds up; it has bled off after ~12 s.
    for (int i = 1; i <= 20 * 400; ++i) {
        t += params.step.seconds();
        TrackingSetpoint sp;
        const double c = std::cos(omega * t), s = std::sin(omega * t);
        sp.position = Eigen::Vector3d(radius * c, radius * s, 1.5);
        sp.velocity = Eigen::Vector3d(-radius * omega * s, radius * omega * c, 0.0);
        sp.acceleration =
            Eigen::Vector3d(-radius * omega * omega * c, -radius * omega * omega * s, 0);
        v.set_setpoint(sp);
        v.step_once();
        if (t > 12.0) worst = std::max(worst, (v.position() - sp.position).norm());
    }
    EXPECT_LT(worst, 0.15);
}

TEST(Vehicle, RestsOnTheGroundDisarmedAndFallsWhenDisarmedInTheAir) {
    VehicleParams params;
    Vehicle ground(params, Eigen::Vector3d(1, 2, 0), 0.0, Timestamp::from_seconds(0.0));
    ground.advance_to(Timestamp::from_seconds(1.0));
    EXPECT_TRUE(ground.landed());
    EXPECT_EQ(ground.position(), Eigen::Vector3d(1, 2, 0));

    Vehicle air = hovering(params, Eigen::Vector3d(0, 0, 1.0));
    air.set_armed(false);
    air.advance_to(Timestamp::from_seconds(3.0));
    EXPECT_TRUE(air.landed());
    EXPECT_DOUBLE_EQ(air.position().z(), 0.0);
    EXPECT_EQ(air.velocity(), Eigen::Vector3d::Zero());
}

TEST(Vehicle, YawFollowsTheSetpointAtTheRateLimit) {
    VehicleParams params;
    Vehicle v = hovering(params, Eigen::Vector3d(0, 0, 1.5));
    TrackingSetpoint sp;
    sp.position = Eigen::Vector3d(0, 0, 1.5);
    sp.yaw = 3.0;
    v.set_setpoint(sp);
    double max_rate = 0.0, previous = v.yaw();
    for (int i = 1; i <= 3 * 400; ++i) {
        v.step_once();
        max_rate =
            std::max(max_rate, std::fabs(wrap_angle(v.yaw() - previous)) / params.step.seconds());
        previous = v.yaw();
    }
    EXPECT_LE(max_rate, params.max_yaw_rate + 1e-6);
    EXPECT_GT(max_rate, params.max_yaw_rate - 1e-6);
    EXPECT_NEAR(v.yaw(), 3.0, 0.01);
    // Across the +-pi seam the short way round.
    sp.yaw = -3.0;
    v.set_setpoint(sp);
    v.advance_to(v.time() + Duration::from_seconds(2.0));
    EXPECT_NEAR(wrap_angle(v.yaw() + 3.0), 0.0, 0.01);
}

TEST(Vehicle, OrientationCombinesYawAndTheThrustTilt) {
    Vehicle v = hovering(VehicleParams{}, Eigen::Vector3d(0, 0, 1.5));
    TrackingSetpoint sp;
    sp.position = Eigen::Vector3d(5.0, 0.0, 1.5);
    sp.yaw = kPi / 2;
    v.set_setpoint(sp);
    v.advance_to(v.time() + Duration::from_seconds(0.7));
    const Eigen::Matrix3d r = v.orientation().toRotationMatrix();
    const Eigen::Vector3d thrust_dir = v.thrust_acceleration().normalized();
    EXPECT_LT((r.col(2) - thrust_dir).norm(), 1e-9);
    EXPECT_GT(v.tilt(), 0.1);
    // The body x axis points along the heading, up to the tilt.
    EXPECT_NEAR(std::atan2(r(1, 0), r(0, 0)), v.yaw(), 0.05);
    EXPECT_NEAR(v.orientation().norm(), 1.0, 1e-12);
}

TEST(Vehicle, PhysicsDoesNotDependOnHowTimeIsSliced) {
    VehicleParams params;
    Vehicle a = hovering(params, Eigen::Vector3d(0, 0, 1.5));
    Vehicle b = hovering(params, Eigen::Vector3d(0, 0, 1.5));
    TrackingSetpoint sp;
    sp.position = Eigen::Vector3d(1.0, -2.0, 2.0);
    a.set_setpoint(sp);
    b.set_setpoint(sp);
    a.advance_to(Timestamp::from_seconds(4.0));
    for (std::int64_t us = 1000000; us <= 4000000; us += 3333) b.advance_to(Timestamp::from_us(us));
    b.advance_to(Timestamp::from_seconds(4.0));
    EXPECT_EQ(a.time(), b.time());
    EXPECT_EQ(a.position(), b.position());  // bit for bit
    EXPECT_EQ(a.velocity(), b.velocity());
}

}  // namespace
}  // namespace kestrel::sim
