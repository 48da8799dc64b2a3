// Depth frames into the tracker's map: during take-off a frame waits until there is a target to
// mask (the person standing in front of a vehicle on the ground is not seen by the target
// cameras, which look up at them, but their legs are in the depth image).
#include <gtest/gtest.h>

#include <vector>

#include "tracker_harness.hpp"

namespace kestrel::tracker::test {
namespace {

// A 16 x 12 image of a wall 1.5 m ahead of a camera looking along the body's x axis.
struct WallFrame {
    std::vector<std::uint16_t> depth = std::vector<std::uint16_t>(16 * 12, 1500);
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

}  // namespace
}  // namespace kestrel::tracker::test
