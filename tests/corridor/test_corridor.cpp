#include <gtest/gtest.h>

#include <memory>

#include "alloc_guard.hpp"
#include "base/rng.hpp"
#include "corridor/corridor.hpp"
#include "corridor/corridor_check.hpp"
#include "corridor/polyline_path.hpp"
#include "params/params.hpp"
#include "search/kinodynamic_search.hpp"
#include "tests/search/search_test_support.hpp"

namespace kestrel::corridor {
namespace {

using test::Line;

void expect_growth_bounded(const IVector<Eigen::AlignedBox3d>& cubes, const CorridorConfig& c) {
    for (const auto& box : cubes) {
        EXPECT_LE(box.sizes().maxCoeff(), 2.0 * (c.max_growth_m + c.overlap_m) + 1e-9);
    }
}

TEST(CorridorConfig, DefaultsEqualTheSchema) {
    const CorridorConfig a = CorridorConfig::from_params(Params{}), b;
    EXPECT_EQ(a.max_growth_m, b.max_growth_m);
    EXPECT_EQ(a.growth_step_m, b.growth_step_m);
    EXPECT_EQ(a.overlap_m, b.overlap_m);
    EXPECT_EQ(b.validate(), Status::kOk);
    CorridorConfig bad;
    bad.overlap_m = 0.0;
    EXPECT_EQ(bad.validate(), Status::kInvalidArgument);
}

TEST(Corridor, ShortPathInOpenSpaceIsSplitIntoTwoPieces) {
    const sim::World world = test::empty_world();
    Corridor<8> corridor;
    const Line line(Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0.4, 0.1, 1), 1.0);
    ASSERT_EQ(corridor.build(world, line, CorridorConfig{}), CorridorStatus::kOk);
    EXPECT_TRUE(corridor.stats.split);
    EXPECT_EQ(corridor.cubes.size(), 2u);
    const CorridorCheck check =
        check_corridor(world, line, corridor.cubes, corridor.meetings, 0.005);
    EXPECT_TRUE(check.ok());
    // A zero-length path still gives two pieces.
    const Line point(Eigen::Vector3d(1, 1, 1),
                     Eigen::Vector3d(1, 1, 1) + Eigen::Vector3d(1e-12, 0, 0), 1.0);
    ASSERT_EQ(corridor.build(world, point, CorridorConfig{}), CorridorStatus::kOk);
    EXPECT_EQ(corridor.cubes.size(), 2u);
}

TEST(Corridor, LongPathGivesOverlappingFreeCubesThatContainIt) {
    std::vector<sim::Obstacle> obstacles;
    for (double x = 1.0; x < 8.0; x += 1.5) {
        sim::Obstacle o;
        o.center = Eigen::Vector2d(x, 0.9);
        o.radius = 0.4;
        obstacles.push_back(o);
    }
    const sim::World world = test::empty_world(obstacles);
    Corridor<64> corridor;
    const Line line(Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(8, 0, 1.5), 2.0);
    const CorridorConfig config;
    ASSERT_EQ(corridor.build(world, line, config), CorridorStatus::kOk);
    EXPECT_GE(corridor.cubes.size(), 8u);
    const CorridorCheck check =
        check_corridor(world, line, corridor.cubes, corridor.meetings, 0.005);
    EXPECT_TRUE(check.ok()) << check.cubes_free << check.overlaps_valid << check.path_contained;
    EXPECT_GE(check.min_overlap_m, config.overlap_m / 4 * 2 - 1e-9);
    expect_growth_bounded(corridor.cubes, config);
    for (std::size_t i = 0; i < corridor.meetings.size(); ++i) {
        EXPECT_LT((line.position(corridor.meetings[i].time) - corridor.meetings[i].point).norm(),
                  1e-9);
        if (i > 0) {
            EXPECT_GT(corridor.meetings[i].time, corridor.meetings[i - 1].time);
        }
    }
}

// A path that first heads a little way towards a box's corner, then turns back past it: the
// cube must reach along the short first leg before it widens towards the box, or no cube fits
// the turn (grown the other way round, the cube's +x face meets the box within 0.32 m).
TEST(Corridor, TheCubeReachesAlongAShortLegBeforeItWidens) {
    sim::Obstacle box;
    box.shape = sim::ObstacleShape::kBox;
    box.center = Eigen::Vector2d(1.05, 1.1);
    box.half_size = Eigen::Vector2d(0.45, 0.45);  // footprint from (0.6, 0.65)
    const sim::World world = test::empty_world({box});
    StaticVector<Eigen::Vector3d, 4> points;
    for (const Eigen::Vector3d& p : {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0.3, 0, 1),
                                     Eigen::Vector3d(0.0, 0.2, 1), Eigen::Vector3d(-0.6, 0.2, 1)})
        ASSERT_TRUE(points.push_back(p));
    const PolylinePath path(points, 1.0);
    Corridor<16> corridor;
    ASSERT_EQ(corridor.build(world, path, CorridorConfig{}), CorridorStatus::kOk);
    const CorridorCheck check =
        check_corridor(world, path, corridor.cubes, corridor.meetings, 0.005);
    EXPECT_TRUE(check.ok()) << check.cubes_free << check.overlaps_valid << check.path_contained;
    expect_growth_bounded(corridor.cubes, CorridorConfig{});
}

TEST(Corridor, SearchPathsInBenchmarkWorldsGiveValidCorridors) {
    auto search = std::make_unique<search::KinodynamicSearch<4000, 4000>>();
    ASSERT_EQ(search->configure(search::SearchConfig{}), Status::kOk);
    auto result = std::make_unique<search::SearchResult>();
    auto corridor = std::make_unique<Corridor<64>>();
    Rng rng(31);
    int built = 0, attempted = 0;
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
        const sim::World world = test::benchmark_world(seed, Eigen::Vector2d(0, 0));
        for (int q = 0; q < 15; ++q) {
            const double heading = rng.uniform(-3.14, 3.14);
            const Eigen::Vector3d dir(std::cos(heading), std::sin(heading), 0.0);
            search::KinoState start;
            start.position = Eigen::Vector3d(0, 0, 1);
            start.velocity = 1.5 * dir;
            const test::ConstantVelocityTarget target(start.position + 2.5 * dir, 2.0 * dir);
            if (!search::is_complete(search->plan(world, start, target, *result))) continue;
            ++attempted;
            const CorridorStatus status = corridor->build(world, result->path, CorridorConfig{});
            if (status != CorridorStatus::kOk) continue;
            ++built;
            const CorridorCheck check =
                check_corridor(world, result->path, corridor->cubes, corridor->meetings, 0.005);
            EXPECT_TRUE(check.ok()) << seed << " " << q;
            expect_growth_bounded(corridor->cubes, CorridorConfig{});
        }
    }
    // Paths that squeeze diagonally past an inflated box corner can leave no cube room
    // (kBlocked); they are rare (about 1-3 % in the benchmark) but not absent.
    EXPECT_GE(built, attempted * 9 / 10);
    EXPECT_GT(attempted, 40);
}

TEST(Corridor, CapacityAndBlockedStartAreReported) {
    const sim::World world = test::empty_world();
    Corridor<2> small;
    const Line line(Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(6, 0, 1), 2.0);
    EXPECT_EQ(small.build(world, line, CorridorConfig{}), CorridorStatus::kCapacity);
    EXPECT_EQ(small.cubes.size(), 2u);
    Corridor<8> corridor;
    const Line low(Eigen::Vector3d(0, 0, 0.2), Eigen::Vector3d(1, 0, 1),
                   2.0);  // below the ground limit
    EXPECT_EQ(corridor.build(world, low, CorridorConfig{}), CorridorStatus::kStartBlocked);
}

TEST(Corridor, DeterministicAndNoHeap) {
    const sim::World world = test::benchmark_world(2, Eigen::Vector2d(0, 0));
    auto a = std::make_unique<Corridor<64>>();
    auto b = std::make_unique<Corridor<64>>();
    const Line line(Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0.5, 3.0, 1.2), 2.0);
    {
        test::NoHeapScope guard("corridor");
        for (int i = 0; i < 20; ++i) a->build(world, line, CorridorConfig{});
        b->build(world, line, CorridorConfig{});
    }
    ASSERT_EQ(a->cubes.size(), b->cubes.size());
    for (std::size_t i = 0; i < a->cubes.size(); ++i) {
        EXPECT_EQ(a->cubes[i].min(), b->cubes[i].min());
        EXPECT_EQ(a->cubes[i].max(), b->cubes[i].max());
    }
}

}  // namespace
}  // namespace kestrel::corridor
