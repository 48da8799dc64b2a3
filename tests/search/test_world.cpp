#include <gtest/gtest.h>

#include "base/rng.hpp"
#include "platform_linux/sim/world.hpp"

namespace kestrel::sim {
namespace {

TEST(World, PlacesThePapersObstacleCountWithGapsAndAClearStart) {
    WorldConfig config;
    const World world = World::generate(config, 2);
    // Random sequential placement with a 0.8 m gap jams near 140 in 20 x 20 m.
    EXPECT_GE(world.placed(), 130);
    EXPECT_LE(world.placed(), 140);
    EXPECT_LE(world.tries_used(), config.max_tries);
    const auto& obstacles = world.obstacles();
    for (std::size_t i = 0; i < obstacles.size(); ++i) {
        const Obstacle& o = obstacles[i];
        const Eigen::Vector2d half = footprint_half_extent(o);
        EXPECT_EQ(half.x(), half.y());  // square boxes
        EXPECT_GE(half.x(), config.radius_min);
        EXPECT_LE(half.x(), config.radius_max);
        EXPECT_EQ(o.z_min, 0.0);  // standing on the ground
        EXPECT_GE(o.z_max, config.height_min);
        EXPECT_LE(o.z_max, config.height_max);
        EXPECT_LE(std::fabs(o.center.x()) + half.x(), 10.0 + 1e-9);
        EXPECT_LE(std::fabs(o.center.y()) + half.y(), 10.0 + 1e-9);
        const double bound = o.shape == ObstacleShape::kBox ? half.norm() : o.radius;
        EXPECT_GE(o.center.norm() - bound, config.start_clear_radius - 1e-9);
        for (std::size_t j = i + 1; j < obstacles.size(); ++j) {
            EXPECT_GE(obstacle_gap(o, obstacles[j]), config.min_gap - 1e-9);
        }
    }
}

TEST(World, BoundedTriesReportWhatFits) {
    WorldConfig config;
    config.min_gap = 1.0;
    config.obstacle_count = 200;
    config.max_tries = 5000;
    const World world = World::generate(config, 1);
    EXPECT_LT(world.placed(), 200);
    EXPECT_GT(world.placed(), 80);
    EXPECT_EQ(world.tries_used(), 5000);
}

TEST(World, SameSeedSameWorld) {
    WorldConfig config;
    config.max_tries = 20000;
    const World a = World::generate(config, 9), b = World::generate(config, 9);
    ASSERT_EQ(a.placed(), b.placed());
    for (int i = 0; i < a.placed(); ++i) {
        EXPECT_EQ(a.obstacles()[i].center, b.obstacles()[i].center);
        EXPECT_EQ(a.obstacles()[i].shape, b.obstacles()[i].shape);
        EXPECT_EQ(a.obstacles()[i].radius, b.obstacles()[i].radius);
        EXPECT_EQ(a.obstacles()[i].half_size, b.obstacles()[i].half_size);
        EXPECT_EQ(a.obstacles()[i].z_max, b.obstacles()[i].z_max);
    }
}

TEST(World, KeepOutSegmentsStayClear) {
    const std::vector<KeepOut> keep = {{Eigen::Vector2d(-9, -9), Eigen::Vector2d(9, 9), 0.7}};
    WorldConfig config;
    config.max_tries = 20000;
    const World world = World::generate(config, 3, keep);
    for (const Obstacle& o : world.obstacles()) {
        // Distance from the centre to the line y = x, minus the bounding radius.
        const double d = std::fabs(o.center.x() - o.center.y()) / std::sqrt(2.0);
        const double bound = o.shape == ObstacleShape::kBox ? o.half_size.norm() : o.radius;
        EXPECT_GE(d - bound, 0.7 - 1e-9);
    }
}

TEST(World, InflationGroundCeilingAndBounds) {
    Obstacle pillar;
    pillar.center = Eigen::Vector2d(0, 0);
    pillar.radius = 0.5;
    pillar.z_max = 1.5;
    const World world(WorldConfig{}, {pillar});
    EXPECT_FALSE(world.is_free(Eigen::Vector3d(0.79, 0, 1)));  // within r + 0.3
    EXPECT_TRUE(world.is_free(Eigen::Vector3d(0.81, 0, 1)));
    EXPECT_FALSE(world.is_free(Eigen::Vector3d(0, 0, 1.79)));  // below h + 0.3
    EXPECT_TRUE(world.is_free(Eigen::Vector3d(0, 0, 1.81)));
    EXPECT_FALSE(world.is_free(Eigen::Vector3d(3, 3, 0.29)));  // ground
    EXPECT_FALSE(world.is_free(Eigen::Vector3d(3, 3, 2.71)));  // ceiling
    EXPECT_FALSE(world.is_free(Eigen::Vector3d(10.01, 0, 1)));
    EXPECT_FALSE(world.is_free(Eigen::Vector3d(NAN, 0, 1)));
}

// is_box_free must agree with is_free: a free box has only free points, and a box holding an
// occupied point is not free.
TEST(World, BoxQueryAgreesWithPointQuery) {
    WorldConfig config;
    config.max_tries = 20000;
    const World world = World::generate(config, 5);
    Rng rng(6);
    int free_boxes = 0;
    for (int trial = 0; trial < 3000; ++trial) {
        const Eigen::Vector3d c(rng.uniform(-9, 9), rng.uniform(-9, 9), rng.uniform(0.3, 2.7));
        const Eigen::Vector3d half(rng.uniform(0.0, 0.6), rng.uniform(0.0, 0.6),
                                   rng.uniform(0.0, 0.4));
        const Eigen::AlignedBox3d box(c - half, c + half);
        bool all_free = true;
        for (int i = 0; i <= 6; ++i) {
            for (int j = 0; j <= 6; ++j) {
                for (int k = 0; k <= 6; ++k) {
                    const Eigen::Vector3d f(i / 6.0, j / 6.0, k / 6.0);
                    const Eigen::Vector3d p = box.min() + (box.max() - box.min()).cwiseProduct(f);
                    all_free = all_free && world.is_free(p);
                }
            }
        }
        const bool box_free = world.is_box_free(box);
        if (box_free) {
            ++free_boxes;
            EXPECT_TRUE(all_free) << trial;
        }
        if (!all_free) {
            EXPECT_FALSE(box_free) << trial;
        }
    }
    EXPECT_GT(free_boxes, 300);
}

}  // namespace
}  // namespace kestrel::sim
