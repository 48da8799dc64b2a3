#include <gtest/gtest.h>

#include <cstring>
#include <memory>

#include "alloc_guard.hpp"
#include "base/rng.hpp"
#include "params/params.hpp"
#include "search/kinodynamic_search.hpp"
#include "search_test_support.hpp"

namespace kestrel::search {
namespace {

using test::ConstantVelocityTarget;
using Search = KinodynamicSearch<4000, 4000>;

KinoState state(double x, double y, double z, double vx = 0, double vy = 0, double vz = 0) {
    KinoState s;
    s.position = Eigen::Vector3d(x, y, z);
    s.velocity = Eigen::Vector3d(vx, vy, vz);
    return s;
}

std::unique_ptr<Search> make_search(const SearchConfig& config = SearchConfig{}) {
    auto search = std::make_unique<Search>();
    EXPECT_EQ(search->configure(config), Status::kOk);
    return search;
}

bool same_bits(const SearchResult& a, const SearchResult& b) {
    if (a.status != b.status || a.path.segments.size() != b.path.segments.size()) return false;
    for (std::size_t i = 0; i < a.path.segments.size(); ++i) {
        const Segment &x = a.path.segments[i], &y = b.path.segments[i];
        if (std::memcmp(x.p0.data(), y.p0.data(), sizeof(double) * 3) != 0 ||
            std::memcmp(x.v0.data(), y.v0.data(), sizeof(double) * 3) != 0 ||
            std::memcmp(x.a0.data(), y.a0.data(), sizeof(double) * 3) != 0 ||
            std::memcmp(x.jerk.data(), y.jerk.data(), sizeof(double) * 3) != 0 ||
            std::memcmp(&x.duration, &y.duration, sizeof(double)) != 0) {
            return false;
        }
    }
    return a.counters.expansions == b.counters.expansions &&
           a.counters.nodes_used == b.counters.nodes_used &&
           a.counters.collision_checks == b.counters.collision_checks;
}

TEST(SearchConfig, DefaultsEqualTheSchemaAndValidate) {
    const Params params;
    const SearchConfig a = SearchConfig::from_params(params);
    const SearchConfig b;
    EXPECT_EQ(a.max_speed, b.max_speed);
    EXPECT_EQ(a.max_accel, b.max_accel);
    EXPECT_EQ(a.axis_accel, b.axis_accel);
    EXPECT_EQ(a.input_levels, b.input_levels);
    EXPECT_EQ(a.duration_steps, b.duration_steps);
    EXPECT_EQ(a.max_duration_s, b.max_duration_s);
    EXPECT_EQ(a.time_weight, b.time_weight);
    EXPECT_EQ(a.horizon_weight, b.horizon_weight);
    EXPECT_EQ(a.horizon_s, b.horizon_s);
    EXPECT_EQ(a.goal_blend, b.goal_blend);
    EXPECT_EQ(a.heuristic_weight, b.heuristic_weight);
    EXPECT_EQ(a.goal_motion, b.goal_motion);
    EXPECT_EQ(a.goal_radius_m, b.goal_radius_m);
    EXPECT_EQ(a.voxel_m, b.voxel_m);
    EXPECT_EQ(a.velocity_bin_mps, b.velocity_bin_mps);
    EXPECT_EQ(a.max_expansions, b.max_expansions);
    EXPECT_EQ(a.check_step_m, b.check_step_m);
    EXPECT_EQ(a.analytic_max_s, b.analytic_max_s);
    EXPECT_EQ(a.escape_radius_m, b.escape_radius_m);
    EXPECT_EQ(GridSearchConfig::from_params(params).max_expansions,
              GridSearchConfig{}.max_expansions);
    const SearchConfig defaults;
    EXPECT_EQ(defaults.validate(), Status::kOk);
    SearchConfig bad;
    bad.horizon_s = 10.0;  // 10 / 0.075 primitives do not fit a path
    EXPECT_EQ(bad.validate(), Status::kInvalidArgument);
    bad = SearchConfig{};
    bad.time_weight = 0.0;
    EXPECT_EQ(bad.validate(), Status::kInvalidArgument);
    Search search;
    EXPECT_EQ(search.configure(bad), Status::kInvalidArgument);
}

TEST(KinodynamicSearch, OpenSpaceReachesTheGoalByAnalyticExpansion) {
    const sim::World world = test::empty_world();
    auto search = make_search();
    auto result = std::make_unique<SearchResult>();
    const ConstantVelocityTarget target(Eigen::Vector3d(3, 0, 1), Eigen::Vector3d(1, 0, 0));
    EXPECT_EQ(search->plan(world, state(0, 0, 1, 1, 0, 0), target, *result),
              SearchStatus::kReachedGoal);
    EXPECT_EQ(result->counters.expansions, 0u);
    ASSERT_EQ(result->path.segments.size(), 1u);
    // The analytic expansion ends at the start's goal: x_g(0) = x_tc.
    EXPECT_LT((result->end_state.position - Eigen::Vector3d(3, 0, 1)).norm(), 1e-9);
    EXPECT_LT((result->end_state.velocity - Eigen::Vector3d(1, 0, 0)).norm(), 1e-9);
    EXPECT_TRUE(test::check_path(world, result->path, search->config()).ok());
}

// A goal at the vehicle that runs away at 3 m/s. Frozen where it is (the paper's D), it is
// best met at its speed after a run-up away from it; moving with its velocity, by flying after
// it. So the heuristic ranks a step backwards first with goal_motion 0, a step after the goal
// with goal_motion 1, and in between the more of the goal's motion it keeps, the more it
// favours following.
TEST(KinodynamicSearch, GoalMotionRanksFlyingAfterARunawayGoalFirst) {
    const sim::World world = test::empty_world();
    const ConstantVelocityTarget runaway(Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(3, 0, 0));
    const Eigen::Vector3d p(0, 0, 1);
    double previous_preference = -1e9;
    for (const double motion : {0.0, 0.3, 0.6, 1.0}) {
        SearchConfig config;
        config.goal_motion = motion;
        detail::SearchCore core;
        ASSERT_EQ(core.configure(config), Status::kOk);
        ASSERT_TRUE(core.begin(world, runaway));
        const double h_after = core.heuristic(p, Eigen::Vector3d(1, 0, 0), 0);
        const double h_away = core.heuristic(p, Eigen::Vector3d(-1, 0, 0), 0);
        if (motion == 0.0) {
            EXPECT_LT(h_away, h_after);
        }
        if (motion == 1.0) {
            EXPECT_LT(h_after, h_away);
        }
        EXPECT_GT(h_away - h_after, previous_preference) << motion;
        previous_preference = h_away - h_after;
    }
    SearchConfig bad;
    bad.goal_motion = 1.5;
    EXPECT_EQ(bad.validate(), Status::kInvalidArgument);
}

TEST(KinodynamicSearch, WallForcesSearchAndPathsStayFree) {
    // A wall at x = 2 from y = -3 to 3: the direct OBVP is blocked.
    const sim::World world = test::empty_world(test::wall(2.0, -3.0, 3.0));
    auto search = make_search();
    auto result = std::make_unique<SearchResult>();
    const ConstantVelocityTarget target(Eigen::Vector3d(4, 0, 1), Eigen::Vector3d(0, 0, 0));
    const SearchStatus status = search->plan(world, state(0, 0, 1), target, *result);
    EXPECT_TRUE(is_complete(status)) << to_string(status);
    EXPECT_GT(result->counters.expansions, 0u);
    EXPECT_GE(result->path.segments.size(), 1u);
    const test::PathCheck check = test::check_path(world, result->path, search->config());
    EXPECT_TRUE(check.ok()) << check.free << check.within_speed << check.within_accel
                            << check.continuous;
}

TEST(KinodynamicSearch, BenchmarkWorldsGiveFreePathsWithinLimits) {
    auto search = make_search();
    auto result = std::make_unique<SearchResult>();
    Rng rng(11);
    int complete = 0, total = 0;
    for (std::uint64_t seed = 1; seed <= 6; ++seed) {
        const sim::World world = test::benchmark_world(seed, Eigen::Vector2d(0, 0));
        for (int q = 0; q < 15; ++q) {
            const double heading = rng.uniform(-3.14, 3.14);
            const Eigen::Vector3d dir(std::cos(heading), std::sin(heading), 0.0);
            const KinoState start = state(0, 0, 1.0, 1.5 * dir.x(), 1.5 * dir.y(), 0.0);
            const ConstantVelocityTarget target(Eigen::Vector3d(0, 0, 1) + 2.5 * dir, 2.0 * dir);
            const SearchStatus status = search->plan(world, start, target, *result);
            ++total;
            complete += is_complete(status) ? 1 : 0;
            const test::PathCheck check = test::check_path(world, result->path, search->config());
            EXPECT_TRUE(check.ok())
                << "seed " << seed << " query " << q << " " << to_string(status);
            EXPECT_LE(result->counters.expansions,
                      static_cast<std::uint32_t>(search->config().max_expansions));
            // The end state is the path's end and within the limits.
            const double t = result->path.duration();
            EXPECT_LT((result->path.position(t) - result->end_state.position).norm(), 1e-9);
            EXPECT_LE(result->end_state.velocity.norm(), search->config().max_speed + 1e-9);
        }
    }
    EXPECT_GE(complete, total * 9 / 10);
}

TEST(KinodynamicSearch, BudgetExhaustionReturnsTheBestPartialPath) {
    const sim::World world = test::empty_world(test::wall(2.0, -6.0, 6.0));
    SearchConfig config;
    config.max_expansions = 2;
    config.horizon_s = 6.0;  // deep enough that two expansions cannot reach it
    config.duration_steps = 2;
    auto search = make_search(config);
    auto result = std::make_unique<SearchResult>();
    const ConstantVelocityTarget target(Eigen::Vector3d(4, 0, 1), Eigen::Vector3d(0, 0, 0));
    EXPECT_EQ(search->plan(world, state(0, 0, 1), target, *result), SearchStatus::kBudgetExhausted);
    EXPECT_EQ(result->counters.expansions, 2u);
    EXPECT_FALSE(result->path.segments.empty());
    EXPECT_TRUE(test::check_path(world, result->path, config).ok());
}

TEST(KinodynamicSearch, PoolExhaustionReturnsAPartialPathWithinThePool) {
    const sim::World world = test::empty_world(test::wall(2.0, -6.0, 6.0));
    auto search = std::make_unique<KinodynamicSearch<60, 60>>();
    SearchConfig config;
    config.horizon_s = 6.0;
    config.duration_steps = 2;
    ASSERT_EQ(search->configure(config), Status::kOk);
    auto result = std::make_unique<SearchResult>();
    const ConstantVelocityTarget target(Eigen::Vector3d(4, 0, 1), Eigen::Vector3d(0, 0, 0));
    EXPECT_EQ(search->plan(world, state(0, 0, 1), target, *result), SearchStatus::kPoolExhausted);
    EXPECT_LE(result->counters.nodes_used, 60u);
    EXPECT_TRUE(test::check_path(world, result->path, config).ok());
}

TEST(KinodynamicSearch, RepeatedCallsReuseThePoolAndAreDeterministic) {
    const sim::World world = test::benchmark_world(7, Eigen::Vector2d(0, 0));
    auto first = make_search();
    auto second = make_search();
    auto a = std::make_unique<SearchResult>();
    auto b = std::make_unique<SearchResult>();
    auto c = std::make_unique<SearchResult>();
    const ConstantVelocityTarget target(Eigen::Vector3d(3, 1, 1), Eigen::Vector3d(1.5, 0.5, 0));
    const KinoState start = state(0, 0, 1, 1.0, 0.0, 0.0);
    first->plan(world, start, target, *a);
    // Something else in between, then the same query again on the same and a fresh object.
    const ConstantVelocityTarget other(Eigen::Vector3d(-3, -2, 1.5), Eigen::Vector3d(0, 1, 0));
    first->plan(world, state(0, 0, 1.2), other, *c);
    first->plan(world, start, target, *b);
    EXPECT_TRUE(same_bits(*a, *b));
    second->plan(world, start, target, *c);
    EXPECT_TRUE(same_bits(*a, *c));
}

TEST(KinodynamicSearch, StartInsideAnObstacleIsReportedWithAnEscapePoint) {
    sim::Obstacle pillar;
    pillar.center = Eigen::Vector2d(1, 0);
    pillar.radius = 0.3;
    const sim::World world = test::empty_world({pillar});
    auto search = make_search();
    auto result = std::make_unique<SearchResult>();
    const ConstantVelocityTarget target(Eigen::Vector3d(4, 0, 1), Eigen::Vector3d(0, 0, 0));
    // 0.4 m from the axis: inside the 0.6 m inflated radius.
    EXPECT_EQ(search->plan(world, state(1.4, 0, 1), target, *result), SearchStatus::kStartOccupied);
    ASSERT_TRUE(result->has_escape_point);
    EXPECT_TRUE(world.is_free(result->escape_point));
    // The nearest free lattice point: the inflated boundary (0.6 m from the axis) is occupied.
    EXPECT_LE((result->escape_point - Eigen::Vector3d(1.4, 0, 1)).norm(), 0.25);
    EXPECT_TRUE(result->path.segments.empty());
}

TEST(KinodynamicSearch, NonFiniteInputIsRejected) {
    const sim::World world = test::empty_world();
    auto search = make_search();
    auto result = std::make_unique<SearchResult>();
    const ConstantVelocityTarget target(Eigen::Vector3d(4, 0, 1), Eigen::Vector3d(0, 0, 0));
    EXPECT_EQ(search->plan(world, state(NAN, 0, 1), target, *result), SearchStatus::kInvalidInput);
    const ConstantVelocityTarget broken(Eigen::Vector3d(4, 0, 1), Eigen::Vector3d(INFINITY, 0, 0));
    EXPECT_EQ(search->plan(world, state(0, 0, 1), broken, *result), SearchStatus::kInvalidInput);
}

TEST(KinodynamicSearch, InputsOutsideTheAccelerationBallAreSkipped) {
    // a_mt = a_max puts the cube's corners outside |u| <= a_max; none may be used.
    const sim::World world = test::empty_world(test::wall(2.0, -3.0, 3.0));
    SearchConfig config;
    config.axis_accel = config.max_accel;
    auto search = make_search(config);
    auto result = std::make_unique<SearchResult>();
    const ConstantVelocityTarget target(Eigen::Vector3d(4, 0, 1), Eigen::Vector3d(0, 0, 0));
    search->plan(world, state(0, 0, 1), target, *result);
    EXPECT_TRUE(test::check_path(world, result->path, config).within_accel);
}

TEST(KinodynamicSearch, NoHeapOverManySearches) {
    const sim::World world = test::benchmark_world(3, Eigen::Vector2d(0, 0));
    auto search = make_search();
    auto result = std::make_unique<SearchResult>();
    Rng rng(5);
    test::NoHeapScope guard("kinodynamic search");
    for (int q = 0; q < 40; ++q) {
        const double heading = rng.uniform(-3.14, 3.14);
        const Eigen::Vector3d dir(std::cos(heading), std::sin(heading), 0.0);
        const ConstantVelocityTarget target(Eigen::Vector3d(0, 0, 1) + 3.0 * dir, 2.5 * dir);
        search->plan(world, state(0, 0, 1, 2.0 * dir.x(), 2.0 * dir.y(), 0), target, *result);
    }
}

}  // namespace
}  // namespace kestrel::search
