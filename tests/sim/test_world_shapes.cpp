#include <gtest/gtest.h>

#include "platform_linux/sim/world.hpp"

namespace kestrel::sim {
namespace {

// Hand-made worlds: boxes with unequal half sizes, obstacles floating above the ground, and an
// arena that does not start at the origin.
TEST(WorldShapes, RectangularBoxesFloatingObstaclesAndOffsetArena) {
    WorldConfig config;
    config.bounds_min = Eigen::Vector3d(0, 0, 1);
    config.bounds_max = Eigen::Vector3d(8, 4, 5);
    Obstacle beam;  // a beam across x at height 3-3.5
    beam.shape = ObstacleShape::kBox;
    beam.center = Eigen::Vector2d(4, 2);
    beam.half_size = Eigen::Vector2d(2.0, 0.25);
    beam.z_min = 3.0;
    beam.z_max = 3.5;
    const World world(config, {beam});
    EXPECT_EQ(world.bounds().min(), config.bounds_min);
    EXPECT_EQ(world.bounds().max(), config.bounds_max);
    EXPECT_TRUE(world.is_free(Eigen::Vector3d(4, 2, 2.5)));   // under the beam
    EXPECT_FALSE(world.is_free(Eigen::Vector3d(4, 2, 2.8)));  // within 0.3 below it
    EXPECT_FALSE(world.is_free(Eigen::Vector3d(5.9, 2, 3.2)));
    EXPECT_FALSE(world.is_free(Eigen::Vector3d(4, 2.5, 3.2)));  // y half 0.25 + 0.3
    EXPECT_TRUE(world.is_free(Eigen::Vector3d(4, 2.56, 3.2)));
    EXPECT_TRUE(world.is_free(Eigen::Vector3d(6.31, 2, 3.2)));
    EXPECT_FALSE(world.is_free(Eigen::Vector3d(1, 1, 1.29)));  // floor at 1
    EXPECT_FALSE(world.is_free(Eigen::Vector3d(1, 1, 4.71)));  // ceiling at 5
    EXPECT_TRUE(world.is_free(Eigen::Vector3d(1, 1, 4.69)));
    EXPECT_FALSE(world.is_free(Eigen::Vector3d(-0.01, 1, 2)));
    EXPECT_FALSE(world.is_free(Eigen::Vector3d(1, 4.01, 2)));
    EXPECT_FALSE(world.is_box_free(
        Eigen::AlignedBox3d(Eigen::Vector3d(3, 1, 1.5), Eigen::Vector3d(3.2, 3, 2.9))));
    EXPECT_NEAR(world.distance_2d(Eigen::Vector2d(4, 3)), 0.75, 1e-12);
    EXPECT_EQ(footprint_half_extent(beam), beam.half_size);
}

TEST(WorldShapes, GeneratorStandsObstaclesOnTheArenaFloor) {
    WorldConfig config;
    config.bounds_min = Eigen::Vector3d(5, -3, 0.5);
    config.bounds_max = Eigen::Vector3d(15, 7, 3.5);
    config.start = Eigen::Vector2d(10, 2);
    config.obstacle_count = 30;
    config.max_tries = 5000;
    const World world = World::generate(config, 4);
    EXPECT_EQ(world.placed(), 30);
    for (const Obstacle& o : world.obstacles()) {
        const Eigen::Vector2d h = footprint_half_extent(o);
        EXPECT_GE(o.center.x() - h.x(), 5.0 - 1e-9);
        EXPECT_LE(o.center.x() + h.x(), 15.0 + 1e-9);
        EXPECT_GE(o.center.y() - h.y(), -3.0 - 1e-9);
        EXPECT_LE(o.center.y() + h.y(), 7.0 + 1e-9);
        EXPECT_EQ(o.z_min, 0.5);
        EXPECT_GE(o.z_max - o.z_min, config.height_min);
        EXPECT_LE(o.z_max - o.z_min, config.height_max);
    }
    // Deterministic.
    const World again = World::generate(config, 4);
    for (int i = 0; i < world.placed(); ++i) {
        EXPECT_EQ(world.obstacles()[i].center, again.obstacles()[i].center);
    }
}

TEST(WorldShapes, ObstacleGapOfRectangles) {
    Obstacle a, b;
    a.shape = b.shape = ObstacleShape::kBox;
    a.half_size = Eigen::Vector2d(1.0, 0.2);
    b.half_size = Eigen::Vector2d(0.2, 1.0);
    b.center = Eigen::Vector2d(2.0, 0.0);
    EXPECT_NEAR(obstacle_gap(a, b), 0.8, 1e-12);
    Obstacle c;  // cylinder
    c.radius = 0.5;
    c.center = Eigen::Vector2d(0.0, 1.0);
    EXPECT_NEAR(obstacle_gap(a, c), 0.3, 1e-12);
}

}  // namespace
}  // namespace kestrel::sim
