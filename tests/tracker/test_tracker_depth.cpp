// Depth frames into the tracker's map: during take-off a frame waits until there is a target to
// mask (the person standing in front of a vehicle on the ground is not seen by the target
// cameras, which look up at them, but their legs are in the depth image); once the person is
// lost, nothing is masked where the prediction puts them.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "tracker_harness.hpp"

namespace kestrel::tracker::test {
namespace {

// A 16 x 12 image of a wall 1.5 m (or `mm`) ahead of a camera looking along the body's x axis.
struct WallFrame {
    explicit WallFrame(std::uint16_t mm = 1500) : depth(16 * 12, mm) {}
    std::vector<std::uint16_t> depth;
    map::DepthFrame frame(Timestamp stamp) const {
        map::DepthFrame f;
        f.stamp = stamp;
        f.width = 16;
        f.height = 12;
        f.depth_mm = depth.data();
        f.intrinsics = map::PinholeIntrinsics{16.0, 16.0, 7.5, 5.5};
        Eigen::Matrix3d optical;
        optical << 0, 0, 1, -1, 0, 0, 0, -1, 0;
        f.camera_to_body.linear() = optical;
        return f;
    }
};

// Frames are stamped with the newest vehicle state the tracker has (so the pose is known
// exactly, however the lanes were scheduled); between frames the harness runs until a newer
// state has arrived (a map takes frames in time order only).
void run_until_a_new_state(Harness& h) {
    const Timestamp last = h.tracker().vehicle().stamp;
    for (int i = 0; i < 20 && h.tracker().vehicle().stamp <= last; ++i) h.run(0.01);
}

// Voxels of the wall raised by a hit above the free level the harness's perfect sensor keeps
// around the vehicle (it marks that space free ten times a second, so look right away).
std::size_t hit_ahead(Harness& h) {
    const auto& map = h.tracker().occupancy();
    const Eigen::Vector3d p = h.vehicle().position;
    std::size_t n = 0;
    for (double y = -0.4; y <= 0.4; y += 0.1) {
        for (double dz = -0.2; dz <= 0.2; dz += 0.1) {
            const auto cell = map.grid().cell_of(p + Eigen::Vector3d(1.55, y, dz));
            n += map.cell_log_odds(cell) > map.log_odds_table().clamp_min;
        }
    }
    return n;
}

TEST(TrackerDepth, TakingOffWithoutATargetDefersFramesThenIntegratesThem) {
    Harness h;
    h.detections_on = false;
    h.tracker().command_start_tracking();
    h.run(0.2);
    ASSERT_EQ(h.tracker().state(), TrackerState::kTakeoff);
    const WallFrame wall;
    const std::uint64_t integrated = h.tracker().counters().depth_frames;
    for (int i = 0; i < 3; ++i) {
        map::DepthFrame f = wall.frame(h.tracker().vehicle().stamp);
        const map::IntegrationReport report = h.tracker().on_depth_frame(f);
        EXPECT_EQ(report.status, Status::kNotReady);
        EXPECT_EQ(hit_ahead(h), 0u);
        run_until_a_new_state(h);
    }
    EXPECT_EQ(h.tracker().counters().depth_frames_deferred, 3u);
    EXPECT_EQ(h.tracker().counters().depth_frames, integrated);

    // Once the target is seen, frames are integrated again (masked around it), still taking off.
    h.detections_on = true;
    h.run(0.2);
    ASSERT_EQ(h.tracker().state(), TrackerState::kTakeoff);
    for (int i = 0; i < 3; ++i) {
        map::DepthFrame f = wall.frame(h.tracker().vehicle().stamp);
        EXPECT_EQ(h.tracker().on_depth_frame(f).status, Status::kOk);
        EXPECT_GT(hit_ahead(h), 0u);
        run_until_a_new_state(h);
    }
    EXPECT_EQ(h.tracker().counters().depth_frames_deferred, 3u);
    EXPECT_EQ(h.tracker().counters().depth_frames, integrated + 3u);
}

// Along the body's x axis to where the prediction puts the person now.
std::uint16_t depth_to_predicted_person(Harness& h) {
    const Tracker<SmallCapacities>& t = h.tracker();
    const predict::TargetPrediction& prediction = t.current_prediction();
    const Eigen::Vector3d person = prediction.position(prediction.clamp_time(t.vehicle().stamp));
    const Eigen::Vector3d body_x = t.vehicle().orientation * Eigen::Vector3d::UnitX();
    return static_cast<std::uint16_t>(
        std::lround(1000.0 * (person - t.vehicle().position).dot(body_x)));
}

TEST(TrackerDepth, ALostPersonsPredictedBoxMasksNothing) {
    Harness h;
    start_tracking(h);
    // Seen: the readings on the person are masked.
    const WallFrame seen(depth_to_predicted_person(h));
    map::DepthFrame f = seen.frame(h.tracker().vehicle().stamp);
    const map::IntegrationReport masked = h.tracker().on_depth_frame(f);
    ASSERT_EQ(masked.status, Status::kOk);
    EXPECT_GT(masked.readings_masked, 0u);

    // Lost (re-locating towards the prediction): whatever the depth camera sees where the
    // prediction puts the person is mapped, so the vehicle cannot fly into it unseen.
    h.detections_on = false;
    h.run(h.tracker().config().relocate_timeout_s + 0.2);
    ASSERT_EQ(h.tracker().state(), TrackerState::kRelocating);
    ASSERT_TRUE(h.tracker().current_prediction().has_value());
    const WallFrame lost(depth_to_predicted_person(h));
    f = lost.frame(h.tracker().vehicle().stamp);
    const map::IntegrationReport unmasked = h.tracker().on_depth_frame(f);
    ASSERT_EQ(unmasked.status, Status::kOk);
    EXPECT_EQ(unmasked.readings_masked, 0u);
    EXPECT_GT(unmasked.readings_hit, 0u);
}

// With tracker_unknown_near_stop the near radius of unknown space follows the vehicle's speed:
// unknown space it could not stop short of (the gentle brake, one replan latency, the body) is
// not free. Without it the radius stays the map's.
TEST(TrackerDepth, UnknownSpaceWithinTheStoppingDistanceIsNotFree) {
    TrackerConfig config = test_config();
    config.unknown_near_stop = true;
    const double map_radius = config.map.unknown_near_radius;
    EXPECT_DOUBLE_EQ(config.unknown_near_radius(0.0), map_radius);
    const double at_3 = 0.75 * 9.0 / config.brake_accel + 3.0 * config.replan_latency_s +
                        config.map.unknown_inflation_radius;
    EXPECT_NEAR(config.unknown_near_radius(3.0), std::max(at_3, map_radius), 1e-12);
    EXPECT_GT(config.unknown_near_radius(3.0), map_radius);
    // Faster than any plan flies counts as the top speed: the layer's worst case is bounded.
    const double top = config.top_speed();
    EXPECT_GT(config.unknown_near_radius(top), config.unknown_near_radius(0.9 * top));
    EXPECT_DOUBLE_EQ(config.unknown_near_radius(3.0 * top), config.unknown_near_radius(top));
    for (const bool on : {true, false}) {
        config.unknown_near_stop = on;
        Harness h(config);
        h.target = [](double t) {
            return Eigen::Vector3d(2.0 + 2.5 * std::max(0.0, t - 5.0), 0, 1);
        };
        start_tracking(h);
        double widest = 0.0;
        h.run(3.0, [&] {
            const double radius = h.tracker().occupancy().unknown_near_radius();
            widest = std::max(widest, radius);
            const double speed = h.tracker().vehicle().velocity.norm();
            EXPECT_DOUBLE_EQ(radius, on ? config.unknown_near_radius(speed) : map_radius);
        });
        // Following a runner at 2.5 m/s: 1.3 m of gentle brake and more.
        if (on)
            EXPECT_GT(widest, 1.5);
        else
            EXPECT_DOUBLE_EQ(widest, map_radius);
    }
}

}  // namespace
}  // namespace kestrel::tracker::test
