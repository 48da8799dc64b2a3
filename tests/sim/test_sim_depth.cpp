#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <memory>
#include <vector>

#include "base/rng.hpp"
#include "map/rolling_map.hpp"
#include "platform_linux/sim/sim_depth_camera.hpp"
#include "sim_test_poses.hpp"

namespace kestrel::sim {
namespace {

Obstacle wall_at(double x) {  // a face at `x`, facing -x, wider and taller than the view
    Obstacle o;
    o.shape = ObstacleShape::kBox;
    o.center = Eigen::Vector2d(x + 0.5, 0);
    o.half_size = Eigen::Vector2d(0.5, 9.9);
    o.z_max = 3.0;
    return o;
}

std::vector<std::uint16_t> render(SimDepthCamera& camera, const map::BodyPose& at,
                                  const Eigen::Vector3d* target = nullptr) {
    std::vector<std::uint16_t> image(
        static_cast<std::size_t>(camera.config().width * camera.config().height), 0);
    camera.render(at, target, image.data());
    return image;
}

TEST(SimDepthCamera, WallAndGroundGiveTheirDepthInEveryRenderedPixel) {
    const World world(WorldConfig{}, {wall_at(3.0)});
    SimDepthCamera camera(world, SimDepthCameraConfig{});
    const auto image = render(camera, level_pose(0, 0, 1));
    const SimDepthCameraConfig& c = camera.config();
    int wall = 0, ground = 0;
    for (int v = 0; v < c.height; ++v) {
        const double b = (v - c.intrinsics.cy) / c.intrinsics.fy;  // downwards per metre depth
        for (int u = 0; u < c.width; ++u) {
            const std::uint16_t mm = image[static_cast<std::size_t>(v * c.width + u)];
            if (u % 2 != 0 || v % 2 != 0) {
                ASSERT_EQ(mm, 0) << u << " " << v;  // not read by the mapper: invalid
                continue;
            }
            if (b * 3.0 > 1.0) {  // the ground comes first: depth 1 / b
                ASSERT_EQ(mm, std::lround(1000.0 / b)) << u << " " << v;
                ++ground;
            } else {
                ASSERT_EQ(mm, 3000) << u << " " << v;
                ++wall;
            }
        }
    }
    EXPECT_GT(wall, 40000);
    EXPECT_GT(ground, 10000);
    EXPECT_EQ(camera.counters().rays, static_cast<std::uint64_t>(wall + ground));
}

TEST(SimDepthCamera, CylinderSilhouetteNearAndFar) {
    Obstacle pillar;
    pillar.center = Eigen::Vector2d(3, 0);
    pillar.radius = 0.5;
    pillar.z_max = 3.0;
    const World world(WorldConfig{}, {pillar});
    SimDepthCameraConfig config;
    SimDepthCamera camera(world, config);
    const auto image = render(camera, level_pose(0, 0, 1));
    const int v = 240;                                // b ~ 0: no ground within range
    const double edge = 0.5 / std::sqrt(9.0 - 0.25);  // tangent of the silhouette's half angle
    for (int u = 0; u < config.width; u += 2) {
        const double a = (u - config.intrinsics.cx) / config.intrinsics.fx;
        const std::uint16_t mm = image[static_cast<std::size_t>(v * config.width + u)];
        if (std::fabs(a) < edge - 0.005) {
            EXPECT_GE(mm, 2500);
            EXPECT_LT(mm, 3000);
        } else if (std::fabs(a) > edge + 0.005) {
            EXPECT_EQ(mm, 5000) << u;  // nothing within 4.5 m: a far reading, clears the ray
        }
    }
    EXPECT_EQ(image[static_cast<std::size_t>(v * config.width + 320)], 2500);
    // Too near: inside the blind zone readings are 0.
    const auto near = render(camera, level_pose(2.4, 0, 1));
    EXPECT_EQ(near[static_cast<std::size_t>(v * config.width + 320)], 0);
    EXPECT_GT(camera.counters().too_near, 0u);
    // Sky as no return.
    config.no_return_depth_m = 0.0;
    SimDepthCamera sky(world, config);
    EXPECT_EQ(render(sky, level_pose(0, 0, 1))[static_cast<std::size_t>(v * config.width)], 0);
}

TEST(SimDepthCamera, TheTargetAppearsAsAPersonSizedCylinder) {
    const World world(WorldConfig{}, {});
    SimDepthCamera camera(world, SimDepthCameraConfig{});
    const Eigen::Vector3d target(2, 0, 1.2);
    const auto image = render(camera, level_pose(0, 0, 1, 0.0), &target);
    const auto centre = static_cast<std::size_t>(240 * 640 + 320);
    EXPECT_EQ(image[centre], 1750);  // 2 m minus the 0.25 m radius, on the axis
    EXPECT_GT(camera.counters().hits_target, 100u);
    // Its top at 1.8 m: 0.8 m above the camera, 1.75 m away.
    const int v_top = static_cast<int>(std::floor(241.1 - 0.8 / 1.75 * 385.3));
    EXPECT_EQ(image[static_cast<std::size_t>((v_top + 4) / 2 * 2 * 640 + 320)], 1750);
    EXPECT_EQ(image[static_cast<std::size_t>((v_top - 4) / 2 * 2 * 640 + 320)], 5000);
    const auto without = render(camera, level_pose(0, 0, 1), nullptr);
    EXPECT_EQ(without[centre], 5000);
}

TEST(SimDepthCamera, FramesAt30HzThroughPoll) {
    const World world(WorldConfig{}, {wall_at(3.0)});
    SimDepthCameraConfig config;
    config.latency = Duration::from_ms(10);
    SimDepthCamera camera(world, config);
    map::DepthFrame frame;
    const Eigen::Vector3d target(50, 50, 1);  // out of view
    EXPECT_TRUE(camera.update(Timestamp::from_us(0), level_pose(0, 0, 1), target));
    EXPECT_FALSE(camera.poll(frame));  // latency
    EXPECT_FALSE(camera.update(Timestamp::from_us(10'000), level_pose(0, 0, 1), target));
    ASSERT_TRUE(camera.poll(frame));
    EXPECT_EQ(frame.stamp, Timestamp::from_us(0));
    EXPECT_EQ(frame.width, 640);
    EXPECT_EQ(frame.height, 480);
    EXPECT_EQ(frame.depth_mm[240 * 640 + 320], 3000);
    EXPECT_FALSE(camera.poll(frame));
    EXPECT_FALSE(camera.update(Timestamp::from_us(33'000), level_pose(0, 0, 1), target));
    EXPECT_TRUE(camera.update(Timestamp::from_us(33'333), level_pose(0, 0, 1), target));
    EXPECT_EQ(camera.counters().frames, 2u);
    EXPECT_TRUE((camera.extrinsic().linear() * Eigen::Vector3d::UnitZ())
                    .isApprox(Eigen::Vector3d::UnitX()));
}

TEST(SimDepthCamera, IntegratedFrameMarksTheObstacleOccupied) {
    Obstacle pillar;
    pillar.center = Eigen::Vector2d(2.0, 0.0);
    pillar.radius = 0.3;
    pillar.z_max = 3.0;
    const World world(WorldConfig{}, {pillar});
    SimDepthCameraConfig config;  // a small camera keeps the test fast
    config.width = 160;
    config.height = 120;
    config.intrinsics = map::PinholeIntrinsics{96.0, 96.0, 79.5, 59.5};
    SimDepthCamera camera(world, config);
    const map::BodyPose at = level_pose(0.05, 0.05, 1.0);
    using Map = map::RollingMap<64, 32, 20000>;
    auto map = std::make_unique<Map>();
    // This small camera's pixels are 4x wider than the real one's: every 2nd pixel leaves
    // no gaps between rays at 3.5 m, every 4th would.
    map::MapConfig map_config;
    map_config.pixel_skip = 2;
    ASSERT_EQ(map->init(map_config, at.position), Status::kOk);
    // Occupancy needs a few hits (log-odds): integrate four frames, 30 Hz apart.
    for (int i = 0; i < 4; ++i) {
        ASSERT_TRUE(camera.update(Timestamp::from_us(1'000'000 + 33'334 * i), at,
                                  Eigen::Vector3d(50, 50, 1)));
        map::DepthFrame frame;
        ASSERT_TRUE(camera.poll(frame));
        frame.body = at;
        const map::IntegrationReport report = map->integrate(frame);
        EXPECT_EQ(report.status, Status::kOk);
        EXPECT_GT(report.readings_hit, 100u);
        EXPECT_GT(report.readings_clear, 100u);  // far readings clear free space
    }
    EXPECT_EQ(map->voxel_state(Eigen::Vector3d(1.75, 0.0, 1.0)), map::VoxelState::kOccupied);
    EXPECT_EQ(map->voxel_state(Eigen::Vector3d(1.0, 0.0, 1.0)), map::VoxelState::kFree);
    EXPECT_EQ(map->voxel_state(Eigen::Vector3d(3.0, 1.5, 1.0)), map::VoxelState::kFree);
}

// A pose from yaw, pitch (nose down positive) and roll, in the body's Z-Y-X order.
map::BodyPose tilted_pose(const Eigen::Vector3d& p, double yaw, double pitch, double roll) {
    map::BodyPose b;
    b.position = p;
    b.orientation = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                    Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                    Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX());
    return b;
}

// Renders `at` with the fast renderer and the per-ray reference; returns the largest pixel
// difference (mm) and checks both counted the same rays.
int largest_difference(SimDepthCamera& camera, const map::BodyPose& at,
                       const Eigen::Vector3d* target) {
    const SimDepthCameraCounters before = camera.counters();
    const auto fast = render(camera, at, target);
    const SimDepthCameraCounters middle = camera.counters();
    std::vector<std::uint16_t> exact(fast.size(), 1);
    camera.render_per_ray(at, target, exact.data());
    const SimDepthCameraCounters after = camera.counters();
    EXPECT_EQ(middle.rays - before.rays, after.rays - middle.rays);
    int largest = 0;
    for (std::size_t i = 0; i < fast.size(); ++i) {
        largest = std::max(largest, std::abs(int{fast[i]} - int{exact[i]}));
    }
    return largest;
}

// Random free poses in a seeded forest, level and tilted (roll and pitch up to 30 degrees),
// with the target in view ahead; every pixel of the fast renderer within 1 mm of the exact
// per-ray one.
void expect_fast_matches_exact(std::uint64_t seed, int level_poses, int tilted_poses) {
    const World world = World::generate(WorldConfig{}, seed);
    SimDepthCamera camera(world, SimDepthCameraConfig{});
    Rng rng(seed + 100);
    const double tilt = 30.0 * M_PI / 180.0;
    for (int i = 0; i < level_poses + tilted_poses;) {
        const Eigen::Vector3d p(rng.uniform(-9.5, 9.5), rng.uniform(-9.5, 9.5),
                                rng.uniform(0.5, 2.5));
        const double yaw = rng.uniform(-M_PI, M_PI);
        const double pitch = i < level_poses ? 0.0 : rng.uniform(-tilt, tilt);
        const double roll = i < level_poses ? 0.0 : rng.uniform(-tilt, tilt);
        if (!world.is_free(p)) continue;
        const map::BodyPose at = tilted_pose(p, yaw, pitch, roll);
        // Inside the field of view (|lateral| < half the depth), so that most poses see it.
        const double ahead = rng.uniform(0.5, 4.0);
        const Eigen::Vector3d target =
            p + at.orientation * Eigen::Vector3d(ahead, rng.uniform(-0.5, 0.5) * ahead, 0);
        EXPECT_LE(largest_difference(camera, at, &target), 1)
            << "seed " << seed << " pose " << i << " at " << p.transpose() << " yaw " << yaw
            << " pitch " << pitch << " roll " << roll;
        ++i;
    }
    EXPECT_GT(camera.counters().hits_obstacle, 0u);
    EXPECT_GT(camera.counters().hits_target, 0u);
}

TEST(SimDepthCamera, FastRendererMatchesThePerRayReferenceInAForest) {
    expect_fast_matches_exact(7, 2, 4);
}

TEST(SimDepthCamera, SlowFastRendererMatchesThePerRayReferenceOnManyPoses) {
    for (std::uint64_t seed = 1; seed <= 4; ++seed) expect_fast_matches_exact(seed, 10, 20);
}

// Poses the column culling treats specially: rays near the vertical (a column spans every
// azimuth), a camera on top of an obstacle or inside one, a camera outside the arena, obstacles
// reaching outside it, and every pixel rendered.
TEST(SimDepthCamera, FastRendererMatchesThePerRayReferenceInOddPoses) {
    Obstacle box = wall_at(1.0);
    box.center = Eigen::Vector2d(1.5, 0.5);
    box.half_size = Eigen::Vector2d(0.5, 0.4);
    box.z_max = 1.5;
    Obstacle pillar;
    pillar.center = Eigen::Vector2d(-1.0, 1.0);
    pillar.radius = 0.4;
    pillar.z_max = 2.5;
    Obstacle outside = box;  // straddles the arena's +x wall
    outside.center = Eigen::Vector2d(10.0, 0.0);
    Obstacle floating = pillar;  // not standing on the ground
    floating.center = Eigen::Vector2d(0.5, -1.5);
    floating.z_min = 1.0;
    floating.z_max = 1.6;
    const World world(WorldConfig{}, {box, pillar, outside, floating});
    SimDepthCameraConfig config;
    config.width = 160;
    config.height = 120;
    config.pixel_skip = 1;
    config.intrinsics = map::PinholeIntrinsics{96.0, 96.0, 79.5, 59.5};
    SimDepthCamera camera(world, config);
    const Eigen::Vector3d target(0.8, 0.8, 1.0);
    const double right = M_PI / 2;
    const map::BodyPose poses[] = {
        tilted_pose({0, 0, 2.8}, 0.3, right, 0.0),        // straight down
        tilted_pose({0, 0, 0.5}, -1.0, -right, 0.0),      // straight up
        tilted_pose({0, 0, 1.0}, 0.2, 0.5 * right, 0.3),  // steeply down, rolled
        tilted_pose({1.5, 0.5, 2.0}, 2.0, 0.4, -0.2),     // above the box, over its footprint
        tilted_pose({1.5, 0.5, 1.0}, 0.0, 0.0, 0.0),      // inside the box
        tilted_pose({-1.0, 1.0, 1.0}, 1.0, 0.1, 0.0),     // inside the pillar
        tilted_pose({-1.0, 1.4, 1.0}, 0.0, 0.0, 0.0),     // on the pillar's surface
        tilted_pose({12.0, 0.5, 1.2}, M_PI, 0.2, 0.1),    // outside the arena, looking in
        tilted_pose({8.0, 0.0, 1.2}, 0.0, 0.0, 0.0),      // at the straddling box
        tilted_pose({0.0, -3.0, 1.3}, right, -0.1, 0.0),  // under the floating pillar
        tilted_pose({0.0, 0.0, -0.5}, 0.0, -0.3, 0.0),    // below the ground
    };
    for (const map::BodyPose& at : poses) {
        EXPECT_LE(largest_difference(camera, at, &target), 1) << at.position.transpose();
        EXPECT_LE(largest_difference(camera, at, nullptr), 1) << at.position.transpose();
    }
    // The target around the camera: in every column.
    const Eigen::Vector3d around(0.1, 0.0, 1.0);
    EXPECT_LE(largest_difference(camera, tilted_pose({0, 0, 1}, 0.0, 0.0, 0.0), &around), 1);
}

}  // namespace
}  // namespace kestrel::sim
