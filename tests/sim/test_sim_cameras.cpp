#include <gtest/gtest.h>

#include <cmath>

#include "base/static_vector.hpp"
#include "platform_linux/sim/sim_target_cameras.hpp"
#include "sim_test_poses.hpp"

namespace kestrel::sim {
namespace {

SimTargetCamerasConfig noiseless() {
    SimTargetCamerasConfig c;
    c.noise_sigma_m = 0.0;
    return c;
}

TEST(SimTargetCameras, FieldOfViewAndRangeChooseTheCamera) {
    const World world(WorldConfig{}, {});
    const SimTargetCameras cams(world, noiseless());
    const map::BodyPose at = level_pose(0, 0, 1);
    const double deg = 3.14159265358979 / 180.0;
    const auto dir = [&](double yaw_deg, double dist, double dz = 0.0) {
        return Eigen::Vector3d(dist * std::cos(yaw_deg * deg), dist * std::sin(yaw_deg * deg),
                               1.0 + dz);
    };
    // Ahead: the middle camera only. Body y is left: +60 deg looks left.
    EXPECT_TRUE(cams.sees(1, at, dir(0, 5)));
    EXPECT_FALSE(cams.sees(0, at, dir(0, 5)));
    EXPECT_FALSE(cams.sees(2, at, dir(0, 5)));
    EXPECT_TRUE(cams.sees(2, at, dir(80, 5)));
    EXPECT_TRUE(cams.sees(0, at, dir(-80, 5)));
    EXPECT_TRUE(cams.sees(1, at, dir(30, 5)) && cams.sees(2, at, dir(30, 5)));  // overlap
    EXPECT_FALSE(cams.sees(2, at, dir(106, 5)));                                // beyond 60 + 45
    EXPECT_FALSE(cams.sees(1, at, dir(180, 5)));
    EXPECT_FALSE(cams.sees(1, at, dir(0, 10.1)));  // range
    EXPECT_TRUE(cams.sees(1, at, dir(0, 9.9)));
    // Vertical FOV: 35 deg half angle.
    EXPECT_TRUE(cams.sees(1, at, dir(0, 2, 2 * std::tan(34 * deg))));
    EXPECT_FALSE(cams.sees(1, at, dir(0, 2, -2 * std::tan(36 * deg))));
    // Extrinsics: optical z of camera 2 points along body +60 deg.
    const Eigen::Isometry3d e = cams.extrinsic(2).value();
    EXPECT_NEAR((e.linear() * Eigen::Vector3d::UnitZ() -
                 Eigen::Vector3d(std::cos(60 * deg), std::sin(60 * deg), 0))
                    .norm(),
                0.0, 1e-12);
    EXPECT_NEAR((e.linear() * Eigen::Vector3d::UnitY() + Eigen::Vector3d::UnitZ()).norm(), 0.0,
                1e-12);  // y down
    EXPECT_EQ(cams.extrinsic(3).status(), Status::kNotFound);
}

TEST(SimTargetCameras, OcclusionHidesTheTarget) {
    Obstacle pillar;
    pillar.center = Eigen::Vector2d(2.5, 0);
    pillar.radius = 0.3;
    pillar.z_max = 3.0;
    const World world(WorldConfig{}, {pillar});
    const SimTargetCameras cams(world, noiseless());
    EXPECT_FALSE(cams.sees(1, level_pose(0, 0, 1), Eigen::Vector3d(5, 0, 1)));
    EXPECT_TRUE(cams.sees(1, level_pose(0, 0, 1), Eigen::Vector3d(5, 1, 1)));
}

TEST(SimTargetCameras, DetectionsArriveAfterTheLatencyStampedAtExposure) {
    const World world(WorldConfig{}, {});
    SimTargetCameras cams(world, noiseless());
    StaticVector<hal::TargetDetection, 8> out;
    const Eigen::Vector3d target(4, 0, 1);
    cams.update(Timestamp::from_us(1'000'000), level_pose(0, 0, 1), target);
    EXPECT_EQ(cams.poll(out), 0u);  // 30 ms latency
    cams.update(Timestamp::from_us(1'029'000), level_pose(0, 0, 1), target);
    EXPECT_EQ(cams.poll(out), 0u);
    cams.update(Timestamp::from_us(1'030'000), level_pose(0, 0, 1), target);
    ASSERT_EQ(cams.poll(out), 1u);
    EXPECT_EQ(out[0].stamp, Timestamp::from_us(1'000'000));
    EXPECT_EQ(out[0].camera_id, 1);
    // Optical frame: the target 4 m ahead is on the optical axis.
    EXPECT_NEAR((out[0].position - Eigen::Vector3d(0, 0, 4)).norm(), 0.0, 1e-12);
    // 20 Hz: the next exposure is at 1.05 s.
    cams.update(Timestamp::from_us(1'049'000), level_pose(0, 0, 1), target);
    EXPECT_EQ(cams.counters().exposures, 1u);
    cams.update(Timestamp::from_us(1'050'000), level_pose(0, 0, 1), target);
    EXPECT_EQ(cams.counters().exposures, 2u);
    // Time going backwards is rejected.
    cams.update(Timestamp::from_us(1'000'000), level_pose(0, 0, 1), target);
    EXPECT_EQ(cams.counters().rejected_updates, 1u);
}

TEST(SimTargetCameras, NoiseStatisticsAndDropOut) {
    const World world(WorldConfig{}, {});
    SimTargetCamerasConfig config;
    config.dropout = 0.3;
    config.latency = Duration::from_us(0);
    SimTargetCameras cams(world, config);
    StaticVector<hal::TargetDetection, 4> out;
    const Eigen::Vector3d target(4, 0, 1);
    double sum = 0.0, sum_sq = 0.0;
    int n = 0;
    const int exposures = 4000;
    for (int i = 0; i < exposures; ++i) {
        cams.update(Timestamp::from_us(50'000 * i), level_pose(0, 0, 1), target);
        out.clear();
        cams.poll(out);
        for (const auto& d : out) {
            const Eigen::Vector3d e = d.position - Eigen::Vector3d(0, 0, 4);
            sum += e.sum();
            sum_sq += e.squaredNorm();
            n += 3;
        }
    }
    const double kept = static_cast<double>(n / 3) / exposures;
    EXPECT_NEAR(kept, 0.7, 0.03);
    EXPECT_NEAR(sum / n, 0.0, 0.003);
    EXPECT_NEAR(std::sqrt(sum_sq / n), 0.05, 0.002);
    EXPECT_EQ(cams.counters().dropped + cams.counters().detections,
              static_cast<std::uint64_t>(exposures));
    // Same seed, same detections.
    SimTargetCameras again(world, config);
    SimTargetCameras first(world, config);
    for (int i = 0; i < 20; ++i) {
        StaticVector<hal::TargetDetection, 4> a, b;
        again.update(Timestamp::from_us(50'000 * i), level_pose(0, 0, 1), target);
        first.update(Timestamp::from_us(50'000 * i), level_pose(0, 0, 1), target);
        ASSERT_EQ(again.poll(a), first.poll(b));
        for (std::size_t k = 0; k < a.size(); ++k) EXPECT_EQ(a[k].position, b[k].position);
    }
}

TEST(SimTargetCameras, PollRespectsTheOutputCapacity) {
    const World world(WorldConfig{}, {});
    SimTargetCamerasConfig config = noiseless();
    config.latency = Duration::from_us(0);
    SimTargetCameras cams(world, config);
    const Eigen::Vector3d in_overlap(4 * std::cos(0.5), 4 * std::sin(0.5), 1);  // ~29 deg
    for (int i = 0; i < 3; ++i) {
        cams.update(Timestamp::from_us(50'000 * i), level_pose(0, 0, 1), in_overlap);
    }
    EXPECT_EQ(cams.pending(), 6u);  // two cameras see it
    StaticVector<hal::TargetDetection, 4> out;
    EXPECT_EQ(cams.poll(out), 4u);
    out.clear();
    EXPECT_EQ(cams.poll(out), 2u);
}

}  // namespace
}  // namespace kestrel::sim
