#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "alloc_guard.hpp"
#include "tracker/pose_history.hpp"

namespace kestrel::tracker {
namespace {

VehiclePose pose_at(double t, double x, double yaw, std::uint8_t reset = 0) {
    VehiclePose p;
    p.stamp = Timestamp::from_seconds(t);
    p.position = Eigen::Vector3d(x, 2.0 * x, 1.0);
    p.velocity = Eigen::Vector3d(1.0, 2.0, 0.0);
    p.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
    p.reset_counter = reset;
    return p;
}

TEST(PoseHistory, InterpolatesPositionAndOrientationBetweenPoses) {
    PoseHistory<8> history;
    ASSERT_EQ(history.add(pose_at(1.0, 0.0, 0.0)), Status::kOk);
    ASSERT_EQ(history.add(pose_at(1.1, 0.1, 0.2)), Status::kOk);
    ASSERT_EQ(history.add(pose_at(1.2, 0.2, 0.4)), Status::kOk);
    const Result<VehiclePose> p = history.at(Timestamp::from_seconds(1.15), Duration());
    ASSERT_TRUE(p.ok());
    EXPECT_NEAR(p.value().position.x(), 0.15, 1e-12);
    EXPECT_NEAR(p.value().position.y(), 0.30, 1e-12);
    const double yaw = 2.0 * std::atan2(p.value().orientation.z(), p.value().orientation.w());
    EXPECT_NEAR(yaw, 0.3, 1e-9);
    // Exactly on a stored pose.
    EXPECT_NEAR(history.at(Timestamp::from_seconds(1.1), Duration()).value().position.x(), 0.1,
                1e-12);
}

TEST(PoseHistory, LateAndFutureQueriesAreExplicit) {
    PoseHistory<4> history;
    EXPECT_EQ(history.at(Timestamp::from_seconds(1.0), Duration()).status(), Status::kEmpty);
    for (int i = 0; i < 6; ++i)
        ASSERT_EQ(history.add(pose_at(1.0 + 0.1 * i, 0.1 * i, 0.0)), Status::kOk);
    EXPECT_EQ(history.size(), 4u);  // the two oldest dropped
    EXPECT_EQ(history.at(Timestamp::from_seconds(1.05), Duration()).status(), Status::kNotFound);
    const Duration allowance = Duration::from_ms(50);
    EXPECT_EQ(history.at(Timestamp::from_seconds(1.6), allowance).status(), Status::kNotReady);
    const Result<VehiclePose> ahead = history.at(Timestamp::from_seconds(1.53), allowance);
    ASSERT_TRUE(ahead.ok());
    EXPECT_NEAR(ahead.value().position.x(), 0.5 + 0.03, 1e-9);  // extrapolated with velocity
}

TEST(PoseHistory, RejectsBadPosesAndClearsOnEstimatorReset) {
    PoseHistory<8> history;
    ASSERT_EQ(history.add(pose_at(1.0, 0.0, 0.0)), Status::kOk);
    VehiclePose bad = pose_at(1.1, 0.1, 0.0);
    bad.position.x() = std::numeric_limits<double>::quiet_NaN();
    EXPECT_EQ(history.add(bad), Status::kNotFinite);
    EXPECT_EQ(history.add(pose_at(0.9, 0.0, 0.0)), Status::kOutOfOrder);
    EXPECT_EQ(history.add(pose_at(1.0, 0.0, 0.0)), Status::kOutOfOrder);
    EXPECT_EQ(history.rejects().get(PoseReject::kNotFinite), 1u);
    EXPECT_EQ(history.rejects().get(PoseReject::kOutOfOrder), 2u);
    ASSERT_EQ(history.add(pose_at(1.2, 0.2, 0.0)), Status::kOk);
    bool reset = false;
    ASSERT_EQ(history.add(pose_at(1.3, 50.0, 0.0, 1), &reset), Status::kOk);
    EXPECT_TRUE(reset);
    EXPECT_EQ(history.size(), 1u);
    EXPECT_EQ(history.at(Timestamp::from_seconds(1.25), Duration()).status(), Status::kNotFound);
}

TEST(PoseHistory, SteadyStateAllocatesNothing) {
    PoseHistory<64> history;
    kestrel::test::NoHeapScope guard("pose history");
    for (int i = 0; i < 5000; ++i) {
        (void)history.add(pose_at(0.01 * i, 0.01 * i, 0.001 * i));
        (void)history.at(Timestamp::from_seconds(0.01 * i - 0.105), Duration::from_ms(20));
    }
}

}  // namespace
}  // namespace kestrel::tracker
