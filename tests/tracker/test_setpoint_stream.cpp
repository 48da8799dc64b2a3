// The control lane's setpoint stream over published snapshots.
#include <gtest/gtest.h>

#include "tracker/setpoint_stream.hpp"
#include "tracker/tracker_config.hpp"

namespace kestrel::tracker {
namespace {

using Snapshot = SetpointSnapshot<8>;

hal::VehicleState state_at(double t, const Eigen::Vector3d& p, std::uint8_t reset_counter) {
    hal::VehicleState s;
    s.stamp = Timestamp::from_seconds(t);
    s.position = p;
    s.reset_counter = reset_counter;
    return s;
}

TEST(SetpointStream, SendsNothingBeforeAPublishedSnapshotThatCommands) {
    SetpointGenerator<8> g;
    g.configure(TrackerConfig());
    Snapshot snapshot;
    hal::Setpoint out;
    g.on_vehicle_state(state_at(1.0, Eigen::Vector3d::Zero(), 0));
    EXPECT_FALSE(g.make(Timestamp::from_seconds(1.0), snapshot, out)) << "nothing published";
    snapshot.published = true;
    EXPECT_FALSE(g.make(Timestamp::from_seconds(1.0), snapshot, out)) << "not commanding";
    snapshot.commanding = true;
    snapshot.hover_point = Eigen::Vector3d(1, 2, 1.5);
    ASSERT_TRUE(g.make(Timestamp::from_seconds(1.0), snapshot, out));
    EXPECT_EQ(out.position, snapshot.hover_point);
    EXPECT_EQ(g.setpoints(), 1u);
}

// An estimator reset moves the frame; the snapshot still holds the old one until the planning
// lane has re-anchored it. The stream sends the new frame's position meanwhile, and once the
// re-anchored snapshot arrives it does not shift twice.
TEST(SetpointStream, AnEstimatorResetShiftsTheStreamUntilTheSnapshotHasIt) {
    SetpointGenerator<8> g;
    g.configure(TrackerConfig());
    Snapshot snapshot;
    snapshot.published = true;
    snapshot.commanding = true;
    snapshot.hover_point = Eigen::Vector3d(1, 2, 1.5);
    const Eigen::Vector3d jump(3, -2, 0);
    hal::Setpoint out;
    g.on_vehicle_state(state_at(1.000, Eigen::Vector3d(1, 2, 1.5), 0));
    g.on_vehicle_state(state_at(1.005, Eigen::Vector3d(1, 2, 1.5) + jump, 1));
    ASSERT_TRUE(g.make(Timestamp::from_seconds(1.005), snapshot, out));
    EXPECT_LT((out.position - (snapshot.hover_point + jump)).norm(), 1e-12);
    snapshot.hover_point += jump;  // what the tracker publishes after its own re-anchoring
    snapshot.estimator_resets = 1;
    ASSERT_TRUE(g.make(Timestamp::from_seconds(1.010), snapshot, out));
    EXPECT_LT((out.position - snapshot.hover_point).norm(), 1e-12);
    // A later state with the same counter is no reset.
    g.on_vehicle_state(state_at(1.015, Eigen::Vector3d(1, 2, 1.5) + jump, 1));
    ASSERT_TRUE(g.make(Timestamp::from_seconds(1.015), snapshot, out));
    EXPECT_LT((out.position - snapshot.hover_point).norm(), 1e-12);
}

}  // namespace
}  // namespace kestrel::tracker
