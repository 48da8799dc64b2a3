#include <gtest/gtest.h>

#include <cmath>

#include "base/rng.hpp"
#include "platform_linux/sim/collision.hpp"

namespace kestrel::sim {
namespace {

Obstacle cylinder(double x, double y, double r, double z0 = 0.0, double z1 = 2.0) {
    Obstacle o;
    o.center = Eigen::Vector2d(x, y);
    o.radius = r;
    o.z_min = z0;
    o.z_max = z1;
    return o;
}

Obstacle box(double x, double y, double hx, double hy, double z0 = 0.0, double z1 = 2.0) {
    Obstacle o;
    o.shape = ObstacleShape::kBox;
    o.center = Eigen::Vector2d(x, y);
    o.half_size = Eigen::Vector2d(hx, hy);
    o.z_min = z0;
    o.z_max = z1;
    return o;
}

TEST(Collision, SphereTouchesOrMissesEachShape) {
    const CollisionConfig config;
    const Obstacle c = cylinder(0, 0, 0.5, 0.0, 2.0);
    const Obstacle b = box(0, 0, 0.5, 0.25, 0.0, 2.0);
    const double r = 0.2, e = 1e-3;
    // Side faces.
    EXPECT_TRUE(is_contact(sphere_obstacle_contact(c, {0.7 - e, 0, 1}, r, config)));
    EXPECT_FALSE(is_contact(sphere_obstacle_contact(c, {0.7 + e, 0, 1}, r, config)));
    EXPECT_TRUE(is_contact(sphere_obstacle_contact(b, {0, 0.45 - e, 1}, r, config)));
    EXPECT_FALSE(is_contact(sphere_obstacle_contact(b, {0, 0.45 + e, 1}, r, config)));
    // Top caps and rims.
    EXPECT_TRUE(is_contact(sphere_obstacle_contact(c, {0, 0, 2.2 - e}, r, config)));
    EXPECT_FALSE(is_contact(sphere_obstacle_contact(c, {0, 0, 2.2 + e}, r, config)));
    const double d = (0.2 - e) / std::sqrt(2.0), f = (0.2 + e) / std::sqrt(2.0);
    EXPECT_TRUE(is_contact(sphere_obstacle_contact(b, {0.5 + d, 0.25 + 0, 2.0 + d}, r, config)));
    EXPECT_FALSE(is_contact(sphere_obstacle_contact(b, {0.5 + f, 0.0, 2.0 + f}, r, config)));
    // Box corner: the rounded Minkowski sum, not the bounding box.
    const double g = 0.19 / std::sqrt(3.0);
    EXPECT_TRUE(is_contact(sphere_obstacle_contact(b, {0.5 + g, 0.25 + g, 2.0 + g}, r, config)));
    EXPECT_FALSE(
        is_contact(sphere_obstacle_contact(b, {0.5 + 0.13, 0.25 + 0.13, 2.13}, r, config)));
    // Fully inside.
    EXPECT_TRUE(is_contact(sphere_obstacle_contact(c, {0.1, 0, 1}, 0.05, config)));
}

TEST(Collision, IterationCapCountsAsIntersecting) {
    CollisionConfig capped;
    capped.max_iterations = 0;
    const Obstacle c = cylinder(0, 0, 0.5);
    EXPECT_EQ(sphere_obstacle_contact(c, {5, 0, 1}, 0.2, capped), ContactResult::kIterationCap);
    capped.max_iterations = 1;
    EXPECT_TRUE(is_contact(sphere_obstacle_contact(c, {0.8, 0.3, 1.5}, 0.2, capped)));
    EXPECT_EQ(sphere_obstacle_contact(c, {5, 0, 1}, 0.2, CollisionConfig{}),
              ContactResult::kSeparate);
    // The checker counts it.
    const World world(WorldConfig{}, {c});
    const CollisionChecker checker(world, CollisionConfig{100, 0.5, 0.05});
    EXPECT_FALSE(checker.sphere_hits_obstacle({0.9, 0, 1}, 0.2));
    CollisionConfig zero;
    zero.max_iterations = 0;
    const CollisionChecker strict(world, zero);
    EXPECT_TRUE(strict.sphere_hits_obstacle({0.65, 0.1, 1}, 0.2));  // near: gets to GJK
    EXPECT_EQ(strict.counters().iteration_caps, 1u);
}

TEST(Collision, LineOfSightOcclusionAgreesWithAnalyticRays) {
    WorldConfig config;
    config.max_tries = 20000;
    const World world = World::generate(config, 11);
    const CollisionChecker checker(world);
    Rng rng(4);
    int blocked = 0, trials = 200;
    for (int i = 0; i < trials; ++i) {
        const Eigen::Vector3d a(rng.uniform(-9.5, 9.5), rng.uniform(-9.5, 9.5),
                                rng.uniform(0.2, 2.9));
        const Eigen::Vector3d b(rng.uniform(-9.5, 9.5), rng.uniform(-9.5, 9.5),
                                rng.uniform(0.2, 2.9));
        const bool los = checker.line_of_sight_blocked(a, b);
        bool analytic = false;
        double t = 0.0;
        double nearest = 1e9;  // skip segments grazing a surface (within the sampling error)
        for (const Obstacle& o : world.obstacles()) {
            analytic = analytic || ray_obstacle_hit(o, a, b - a, 0.0, 1.0, &t);
            for (int s = 0; s <= 200; ++s) {
                nearest = std::min(nearest, point_obstacle_distance(o, a + (b - a) * (s / 200.0)));
            }
        }
        if (std::fabs(nearest) < 0.02) continue;
        EXPECT_EQ(los, analytic) << i;
        blocked += los ? 1 : 0;
        EXPECT_EQ(checker.cast_ray(a, b - a, 0.0, 1.0, &t), analytic) << i;
    }
    EXPECT_GT(blocked, 30);
    EXPECT_LT(blocked, trials - 20);
    EXPECT_EQ(checker.counters().iteration_caps, 0u);
    // A thick capsule sees more obstacles than the bare segment.
    const Obstacle pillar = cylinder(0, 0, 0.3);
    const World one(WorldConfig{}, {pillar});
    const CollisionChecker c1(one);
    EXPECT_FALSE(c1.line_of_sight_blocked({-3, 0.5, 1}, {3, 0.5, 1}));
    EXPECT_TRUE(c1.line_of_sight_blocked({-3, 0.5, 1}, {3, 0.5, 1}, 0.25));
    EXPECT_TRUE(c1.line_of_sight_blocked({-3, 0.1, 1}, {3, 0.1, 1}));
    EXPECT_FALSE(c1.line_of_sight_blocked({-3, 0, 2.1}, {3, 0, 2.1}));  // over the top
}

TEST(Collision, ClearanceMatchesAnalyticValues) {
    const World world(WorldConfig{},
                      {cylinder(2, 0, 0.5, 0.0, 1.5), box(-3, 3, 0.5, 1.0, 0.5, 2.5)});
    const CollisionChecker checker(world);
    EXPECT_NEAR(checker.obstacle_clearance({3.5, 0, 1}), 1.0, 1e-12);               // side
    EXPECT_NEAR(checker.obstacle_clearance({2, 0, 2.0}), 0.5, 1e-12);               // above the top
    EXPECT_NEAR(checker.obstacle_clearance({2.5 + 0.3, 0, 1.9}), 0.5, 1e-12);       // rim: 3-4-5
    EXPECT_NEAR(checker.obstacle_clearance({2, 0, 1}), -0.5, 1e-12);                // inside
    EXPECT_NEAR(checker.obstacle_clearance({-3, 3, 0.2}), 0.3, 1e-12);              // under the box
    EXPECT_NEAR(checker.obstacle_clearance({-2.5 + 0.3, 4 + 0.4, 1}), 0.5, 1e-12);  // edge
    EXPECT_NEAR(checker.arena_clearance({9.0, 0, 1}), 1.0, 1e-12);
    EXPECT_NEAR(checker.arena_clearance({0, 0, 2.8}), 0.2, 1e-12);  // ceiling
    EXPECT_NEAR(checker.arena_clearance({0, 0, -0.1}), -0.1, 1e-12);
    EXPECT_NEAR(checker.clearance({9.5, 9.5, 1.5}), 0.5, 1e-12);
    // Far from everything: the ring search must still find the nearest one.
    EXPECT_NEAR(checker.obstacle_clearance({9, -9, 1}), std::hypot(7.0, 9.0) - 0.5, 1e-9);
    // Against brute force in a forest.
    WorldConfig fast;
    fast.max_tries = 20000;
    const World forest = World::generate(fast, 3);
    const CollisionChecker fc(forest);
    Rng rng(8);
    for (int i = 0; i < 200; ++i) {
        const Eigen::Vector3d p(rng.uniform(-10, 10), rng.uniform(-10, 10), rng.uniform(0, 3.5));
        double brute = 1e9;
        for (const Obstacle& o : forest.obstacles()) {
            brute = std::min(brute, point_obstacle_distance(o, p));
        }
        EXPECT_DOUBLE_EQ(fc.obstacle_clearance(p), brute) << i;
    }
}

TEST(Collision, SphereQueriesUseTheIndexAndTheArena) {
    WorldConfig fast;
    fast.max_tries = 20000;
    const World forest = World::generate(fast, 5);
    const CollisionChecker checker(forest);
    Rng rng(9);
    int hits = 0;
    for (int i = 0; i < 400; ++i) {
        const Eigen::Vector3d p(rng.uniform(-9.8, 9.8), rng.uniform(-9.8, 9.8),
                                rng.uniform(0.3, 2.7));
        const double clearance = checker.obstacle_clearance(p);
        if (std::fabs(clearance - 0.2) < 1e-3) continue;
        EXPECT_EQ(checker.sphere_hits_obstacle(p, 0.2), clearance < 0.2) << i;
        hits += clearance < 0.2 ? 1 : 0;
    }
    EXPECT_GT(hits, 20);
    EXPECT_TRUE(checker.sphere_leaves_arena({0, 0, 0.1}, 0.2));  // floor
    EXPECT_TRUE(checker.sphere_leaves_arena({0, 0, 2.9}, 0.2));  // ceiling
    EXPECT_TRUE(checker.sphere_leaves_arena({9.9, 0, 1}, 0.2));  // wall
    EXPECT_TRUE(checker.sphere_leaves_arena({NAN, 0, 1}, 0.2));
    EXPECT_FALSE(checker.sphere_leaves_arena({0, 0, 1}, 0.2));
    // An obstacle reaching outside the arena is still found.
    const World edge(WorldConfig{}, {box(10.5, 0, 1.0, 0.5)});
    const CollisionChecker ec(edge);
    EXPECT_TRUE(ec.sphere_hits_obstacle({9.6, 0, 1}, 0.2));
    EXPECT_TRUE(ec.line_of_sight_blocked({9.0, -2, 1}, {11, 2, 1}));
}

}  // namespace
}  // namespace kestrel::sim
