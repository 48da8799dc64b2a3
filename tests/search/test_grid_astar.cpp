#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <queue>
#include <vector>

#include "alloc_guard.hpp"
#include "base/rng.hpp"
#include "search/grid_astar.hpp"
#include "search/path_repair.hpp"
#include "search_test_support.hpp"

namespace kestrel::search {
namespace {

// A 4 x 4 x 1.2 m arena at 0.2 m cells with random pillars: small enough for Dijkstra.
sim::World small_world(std::uint64_t seed, int pillars) {
    sim::WorldConfig config;
    config.bounds_min = Eigen::Vector3d(-2.0, -2.0, 0.0);
    config.bounds_max = Eigen::Vector3d(2.0, 2.0, 1.2);
    config.resolution = 0.2;
    config.inflation = 0.1;
    config.radius_min = 0.1;
    config.radius_max = 0.3;
    config.height_min = 0.5;
    config.height_max = 1.2;
    config.min_gap = 0.2;
    config.obstacle_count = pillars;
    config.start_clear_radius = 0.0;
    config.max_tries = 2000;
    return sim::World::generate(config, seed);
}

// Reference: Dijkstra over the same lattice (anchored at `from`) inside the map bounds.
double dijkstra_length(const sim::World& world, const Eigen::Vector3d& from,
                       const Eigen::Vector3d& goal) {
    const double res = world.resolution();
    const Eigen::AlignedBox3d b = world.bounds();
    const Eigen::Vector3d lo_f = (b.min() - from) / res, hi_f = (b.max() - from) / res;
    const int lo[3] = {int(std::floor(lo_f.x())), int(std::floor(lo_f.y())),
                       int(std::floor(lo_f.z()))};
    const int hi[3] = {int(std::ceil(hi_f.x())), int(std::ceil(hi_f.y())),
                       int(std::ceil(hi_f.z()))};
    const int nx = hi[0] - lo[0] + 1, ny = hi[1] - lo[1] + 1, nz = hi[2] - lo[2] + 1;
    const auto id = [&](int x, int y, int z) {
        return ((z - lo[2]) * ny + (y - lo[1])) * nx + (x - lo[0]);
    };
    std::vector<double> dist(std::size_t(nx * ny * nz), INFINITY);
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
    dist[std::size_t(id(0, 0, 0))] = 0.0;
    open.push({0.0, id(0, 0, 0)});
    const Eigen::Vector3d g = (goal - from) / res;
    const int goal_id =
        id(int(std::lround(g.x())), int(std::lround(g.y())), int(std::lround(g.z())));
    while (!open.empty()) {
        const auto [d, i] = open.top();
        open.pop();
        if (d > dist[std::size_t(i)]) continue;
        if (i == goal_id) return d;
        const int x = i % nx + lo[0], y = (i / nx) % ny + lo[1], z = i / (nx * ny) + lo[2];
        for (int dz = -1; dz <= 1; ++dz)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    if (!dx && !dy && !dz) continue;
                    const int X = x + dx, Y = y + dy, Z = z + dz;
                    if (X < lo[0] || X > hi[0] || Y < lo[1] || Y > hi[1] || Z < lo[2] || Z > hi[2])
                        continue;
                    if (!world.is_free(from + res * Eigen::Vector3d(X, Y, Z))) continue;
                    const double nd = d + res * std::sqrt(double(dx * dx + dy * dy + dz * dz));
                    if (nd < dist[std::size_t(id(X, Y, Z))]) {
                        dist[std::size_t(id(X, Y, Z))] = nd;
                        open.push({nd, id(X, Y, Z)});
                    }
                }
    }
    return INFINITY;
}

TEST(GridAStar, ReturnsOptimalLengthsCheckedByDijkstra) {
    auto astar = std::make_unique<GridAStar<20000>>();
    StaticVector<Eigen::Vector3d, 512> path;
    Rng rng(21);
    int compared = 0;
    for (std::uint64_t seed = 1; seed <= 8; ++seed) {
        const sim::World world = small_world(seed, 14);
        for (int q = 0; q < 12; ++q) {
            const Eigen::Vector3d from(rng.uniform(-1.8, 1.8), rng.uniform(-1.8, 1.8), 0.6);
            const Eigen::Vector3d to = from + 0.2 * Eigen::Vector3d(std::round(rng.uniform(-8, 8)),
                                                                    std::round(rng.uniform(-8, 8)),
                                                                    std::round(rng.uniform(-2, 2)));
            if (!world.is_free(from) || !world.is_free(to)) continue;
            GridCounters counters;
            const GridStatus status = astar->find_path(world, from, to, path, counters);
            const double reference = dijkstra_length(world, from, to);
            if (std::isinf(reference)) {
                EXPECT_NE(status, GridStatus::kReached);
                continue;
            }
            ASSERT_EQ(status, GridStatus::kReached) << to_string(status);
            EXPECT_NEAR(counters.length_m, reference, 1e-9) << seed << " " << q;
            // Consecutive points are lattice neighbours and every point is free.
            for (std::size_t k = 0; k < path.size(); ++k) {
                EXPECT_TRUE(world.is_free(path[k]));
                if (k > 0) {
                    EXPECT_LE((path[k] - path[k - 1]).norm(), 0.2 * std::sqrt(3.0) + 1e-9);
                }
            }
            EXPECT_EQ(path[0], from);
            EXPECT_LT((path[path.size() - 1] - to).norm(), 1e-9);
            ++compared;
        }
    }
    EXPECT_GE(compared, 30);
}

TEST(GridAStar, BudgetAndPoolExhaustionGivePartialPaths) {
    const sim::World world = test::empty_world(test::wall(2.0, -6.0, 6.0));
    StaticVector<Eigen::Vector3d, 512> path;
    GridCounters counters;
    auto astar = std::make_unique<GridAStar<20000>>();
    GridSearchConfig config;
    config.max_expansions = 10;
    ASSERT_EQ(astar->configure(config), Status::kOk);
    const Eigen::Vector3d from(0, 0, 1), to(4, 0, 1);
    EXPECT_EQ(astar->find_path(world, from, to, path, counters), GridStatus::kBudgetExhausted);
    EXPECT_EQ(counters.expansions, 10u);
    EXPECT_GE(path.size(), 1u);
    EXPECT_EQ(path[0], from);

    auto tiny = std::make_unique<GridAStar<50>>();
    EXPECT_EQ(tiny->find_path(world, from, to, path, counters), GridStatus::kPoolExhausted);
    EXPECT_LE(counters.nodes_used, 50u);
    for (const auto& p : path) EXPECT_TRUE(world.is_free(p));
}

TEST(GridAStar, OccupiedEndsAreReported) {
    sim::Obstacle pillar;
    pillar.center = Eigen::Vector2d(2, 0);
    pillar.radius = 0.5;
    const sim::World world = test::empty_world({pillar});
    StaticVector<Eigen::Vector3d, 64> path;
    GridCounters counters;
    auto astar = std::make_unique<GridAStar<1000>>();
    EXPECT_EQ(
        astar->find_path(world, Eigen::Vector3d(2, 0, 1), Eigen::Vector3d(0, 0, 1), path, counters),
        GridStatus::kStartOccupied);
    EXPECT_EQ(
        astar->find_path(world, Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(2, 0, 1), path, counters),
        GridStatus::kGoalOccupied);
    EXPECT_EQ(astar->find_path(world, Eigen::Vector3d(NAN, 0, 1), Eigen::Vector3d(2, 0, 1), path,
                               counters),
              GridStatus::kInvalidInput);
}

using test::Line;

TEST(PathRepair, BridgesObstaclesWithGridPathsAndKeepsFreeParts) {
    sim::Obstacle pillar;
    pillar.center = Eigen::Vector2d(2, 0);
    pillar.radius = 0.4;
    const sim::World world = test::empty_world({pillar});
    auto astar = std::make_unique<GridAStar<20000>>();
    StaticVector<Eigen::Vector3d, 256> scratch;
    StaticVector<Eigen::Vector3d, 512> out;
    RepairCounters counters;
    const Line through(Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(4, 0, 1), 2.0);
    EXPECT_EQ(repair_path(world, through, *astar, scratch, out, counters), RepairStatus::kRepaired);
    EXPECT_EQ(counters.bridges, 1u);
    EXPECT_GT(counters.occupied_samples, 0u);
    EXPECT_EQ(out[0], Eigen::Vector3d(0, 0, 1));
    EXPECT_LT((out[out.size() - 1] - Eigen::Vector3d(4, 0, 1)).norm(), 1e-9);
    for (std::size_t k = 0; k < out.size(); ++k) {
        EXPECT_TRUE(world.is_free(out[k]));
        if (k > 0) {
            EXPECT_LE((out[k] - out[k - 1]).norm(), 0.1 * std::sqrt(3.0) + 1e-9);
        }
    }
    const Line clear(Eigen::Vector3d(0, 2, 1), Eigen::Vector3d(4, 2, 1), 2.0);
    EXPECT_EQ(repair_path(world, clear, *astar, scratch, out, counters), RepairStatus::kClear);
    const Line into(Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(2, 0, 1), 2.0);
    EXPECT_EQ(repair_path(world, into, *astar, scratch, out, counters), RepairStatus::kRepaired);
    EXPECT_TRUE(counters.trimmed_tail);
}

// A re-location's bridges share one expansion budget: a path through three pillars needs three
// bridges, and with the budget of fewer than all three the repair stops, partial, within it.
TEST(PathRepair, AllBridgesTogetherStayWithinTheSharedExpansionBudget) {
    std::vector<sim::Obstacle> pillars;
    for (double x : {1.5, 3.0, 4.5}) {
        sim::Obstacle pillar;
        pillar.center = Eigen::Vector2d(x, 0);
        pillar.radius = 0.4;
        pillars.push_back(pillar);
    }
    const sim::World world = test::empty_world(pillars);
    auto astar = std::make_unique<GridAStar<20000>>();
    StaticVector<Eigen::Vector3d, 256> scratch;
    StaticVector<Eigen::Vector3d, 512> out;
    const Line through(Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(6, 0, 1), 2.0);
    RepairCounters unlimited;
    ASSERT_EQ(repair_path(world, through, *astar, scratch, out, unlimited),
              RepairStatus::kRepaired);
    ASSERT_EQ(unlimited.bridges, 3u);
    const std::uint32_t budget = unlimited.grid_expansions - 1;
    RepairCounters limited;
    EXPECT_EQ(repair_path(world, through, *astar, scratch, out, limited, budget),
              RepairStatus::kPartial);
    EXPECT_LE(limited.grid_expansions, budget);
    EXPECT_EQ(limited.bridges, 2u) << "the first two bridges fit, the third ran out";
    RepairCounters none;
    EXPECT_EQ(repair_path(world, through, *astar, scratch, out, none, 0u), RepairStatus::kPartial);
    EXPECT_EQ(none.grid_expansions, 0u);
    EXPECT_EQ(none.bridges, 0u);
}

TEST(GridAStar, NoHeapOverManyCalls) {
    const sim::World world = test::benchmark_world(4, Eigen::Vector2d(0, 0));
    auto astar = std::make_unique<GridAStar<20000>>();
    StaticVector<Eigen::Vector3d, 1024> path;
    StaticVector<Eigen::Vector3d, 1024> out;
    GridCounters counters;
    Rng rng(8);
    test::NoHeapScope guard("grid A*");
    for (int q = 0; q < 20; ++q) {
        const Eigen::Vector3d to(rng.uniform(-3, 3), rng.uniform(-3, 3), 1.0);
        astar->find_path(world, Eigen::Vector3d(0, 0, 1), to, path, counters);
        RepairCounters repair;
        const Line line(Eigen::Vector3d(0, 0, 1), to, 2.0);
        repair_path(world, line, *astar, path, out, repair);
    }
}

}  // namespace
}  // namespace kestrel::search
