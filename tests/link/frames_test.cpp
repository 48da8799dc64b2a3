// ENU/FLU <-> NED/FRD: fixed cases with known answers and round trips.
#include "link/frames.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "base/rng.hpp"
#include "math/constants.hpp"

namespace kestrel::link {
namespace {

using kestrel::math::kPi;

TEST(LinkFrames, WorldAndBodyVectors) {
    // 1 m east, 2 m north, 3 m up = 2 m north, 1 m east, 3 m "down" negative.
    EXPECT_TRUE(enu_to_ned({1, 2, 3}).isApprox(Eigen::Vector3d(2, 1, -3)));
    EXPECT_TRUE(ned_to_enu({2, 1, -3}).isApprox(Eigen::Vector3d(1, 2, 3)));
    EXPECT_TRUE(flu_to_frd({1, 2, 3}).isApprox(Eigen::Vector3d(1, -2, -3)));
    EXPECT_TRUE(frd_to_flu({1, -2, -3}).isApprox(Eigen::Vector3d(1, 2, 3)));
}

TEST(LinkFrames, Yaw) {
    EXPECT_NEAR(enu_yaw_to_ned(0.0), kPi / 2, 1e-12);   // facing east
    EXPECT_NEAR(enu_yaw_to_ned(kPi / 2), 0.0, 1e-12);   // facing north
    EXPECT_NEAR(enu_yaw_to_ned(kPi), -kPi / 2, 1e-12);  // facing west
    EXPECT_NEAR(enu_yaw_to_ned(-kPi / 2), kPi, 1e-12);  // facing south: +pi, not -pi
    EXPECT_NEAR(ned_yaw_to_enu(kPi / 2), 0.0, 1e-12);
    EXPECT_DOUBLE_EQ(enu_yaw_rate_to_ned(0.5), -0.5);
}

TEST(LinkFrames, QuaternionKnownAttitudes) {
    // Level, nose east: ENU identity; NED yaw +90 degrees about down.
    const Eigen::Quaterniond level_east = Eigen::Quaterniond::Identity();
    const Eigen::Quaterniond ned = enu_flu_to_ned_frd(level_east);
    const Eigen::Quaterniond expected(Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitZ()));
    EXPECT_NEAR(std::fabs(ned.dot(expected)), 1.0, 1e-12);
    // The rotated body x axis points east in both frames.
    EXPECT_TRUE((ned * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d(0, 1, 0), 1e-12));

    // Any attitude: the body forward axis, expressed in the world, must map like a world vector;
    // body left (FLU y) must map to -(FRD y).
    Rng rng(3);
    for (int i = 0; i < 200; ++i) {
        Eigen::Quaterniond q(rng.normal(), rng.normal(), rng.normal(), rng.normal());
        q.normalize();
        const Eigen::Quaterniond q_ned = enu_flu_to_ned_frd(q);
        const Eigen::Vector3d body_flu(rng.normal(), rng.normal(), rng.normal());
        const Eigen::Vector3d world_enu = q * body_flu;
        const Eigen::Vector3d world_ned = q_ned * flu_to_frd(body_flu);
        EXPECT_TRUE(world_ned.isApprox(enu_to_ned(world_enu), 1e-9));
        const Eigen::Quaterniond back = ned_frd_to_enu_flu(q_ned);
        EXPECT_NEAR(std::fabs(back.dot(q)), 1.0, 1e-12);
        EXPECT_NEAR(std::fabs(q_ned.norm()), 1.0, 1e-12);
    }
}

TEST(LinkFrames, YawAgreesWithQuaternion) {
    for (double yaw_enu : {-3.0, -1.0, 0.0, 0.3, 1.5, 3.1}) {
        const Eigen::Quaterniond q(Eigen::AngleAxisd(yaw_enu, Eigen::Vector3d::UnitZ()));
        const Eigen::Quaterniond q_ned = enu_flu_to_ned_frd(q);
        const Eigen::Vector3d forward = q_ned * Eigen::Vector3d::UnitX();
        EXPECT_NEAR(std::atan2(forward.y(), forward.x()), enu_yaw_to_ned(yaw_enu), 1e-12);
        EXPECT_NEAR(ned_yaw_to_enu(enu_yaw_to_ned(yaw_enu)), yaw_enu, 1e-12);
    }
}

TEST(LinkFrames, RoundTripsAndWireQuaternion) {
    Rng rng(11);
    for (int i = 0; i < 100; ++i) {
        const Eigen::Vector3d v(rng.normal(), rng.normal(), rng.normal());
        EXPECT_EQ(ned_to_enu(enu_to_ned(v)), v);
        EXPECT_EQ(frd_to_flu(flu_to_frd(v)), v);
    }
    const Eigen::Quaterniond q(0.5, -0.5, 0.5, 0.5);
    const std::array<float, 4> wire = to_wire_quaternion(q);
    EXPECT_FLOAT_EQ(wire[0], 0.5F);
    EXPECT_FLOAT_EQ(wire[1], -0.5F);
    EXPECT_TRUE(from_wire_quaternion(wire).isApprox(q));
    EXPECT_TRUE(is_valid_wire_quaternion(wire));
    EXPECT_FALSE(is_valid_wire_quaternion({0, 0, 0, 0}));
    EXPECT_FALSE(is_valid_wire_quaternion({NAN, 0, 0, 1}));
}

}  // namespace
}  // namespace kestrel::link
