#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>

#include "alloc_guard.hpp"
#include "backend/trajectory_optimizer.hpp"
#include "backend_test_support.hpp"

namespace kestrel::backend {
namespace {

using test::BoxWorld;
using test::Corridor;
using test::CorridorCase;
using Optimizer = TrajectoryOptimizer<16, 61, 8>;  // a small board's capacities
using Trajectory = Optimizer::Trajectory;

// Loose limits and a budget large enough to converge: the answer is the true optimum.
BackendConfig converging_config() {
    BackendConfig c;
    c.max_speed = 100.0;
    c.max_accel = 100.0;
    c.barrier_weight = 1e-4;
    c.max_iterations = 3000;
    c.max_evaluations = 10000;
    c.gradient_tolerance = 1e-10;
    c.decrease_tolerance = 0.0;
    c.split_rounds = 0;
    return c;
}

class TrajectoryOptimizerTest : public ::testing::Test {
  protected:
    BackendResult run(const CorridorCase& c, const BackendConfig& config) {
        world_.set_free(c.corridor);
        return optimizer_->optimize(config, world_, c.corridor, c.start, c.end, *out_);
    }
    void expect_valid(const CorridorCase& c, const BackendConfig& config) {
        expect_valid_answer(*out_, c, config, true);
    }
    BoxWorld world_;
    std::unique_ptr<Optimizer> optimizer_ = std::make_unique<Optimizer>();
    std::unique_ptr<Trajectory> out_ = std::make_unique<Trajectory>();
};

TEST_F(TrajectoryOptimizerTest, StraightCorridorGivesTheAnalyticMinimumJerk) {
    CorridorCase c;
    for (int i = 0; i < 3; ++i) {
        (void)c.corridor.push_back(Eigen::AlignedBox3d(Eigen::Vector3d(3.0 * i - 0.5, -0.5, -0.5),
                                                       Eigen::Vector3d(3.0 * i + 3.5, 0.5, 0.5)));
    }
    c.end.p = Eigen::Vector3d(9.0, 0.0, 0.0);
    const BackendConfig config = converging_config();
    const BackendResult r = run(c, config);
    ASSERT_EQ(r.status, BackendStatus::kValidated) << to_string(r.failure);
    EXPECT_FALSE(r.budget_exhausted);
    // J = 720 L^2 / T^5 + rho_t T is minimal at T = (3600 L^2 / rho_t)^(1/6); the barrier only
    // picks where the waypoints fall on the one quintic.
    const double length = 9.0;
    const double expected_t = std::pow(3600.0 * length * length / config.time_weight, 1.0 / 6.0);
    const double total = out_->duration();
    EXPECT_NEAR(total, expected_t, 1e-4 * expected_t);
    for (double t = 0.0; t <= total; t += 0.05) {
        const double s = t / total;
        const double x = length * (10 * std::pow(s, 3) - 15 * std::pow(s, 4) + 6 * std::pow(s, 5));
        EXPECT_NEAR(out_->position(t).x(), x, 1e-4) << t;
        EXPECT_NEAR(out_->position(t).y(), 0.0, 1e-9);
        EXPECT_NEAR(out_->position(t).z(), 0.0, 1e-9);
    }
}

TEST_F(TrajectoryOptimizerTest, SymmetricCorridorGivesSymmetricTrajectory) {
    // A staircase x, y, x is symmetric under p -> (4, 2, 2) - p with time reversed.
    const CorridorCase c = test::zigzag_corridor(2, 2.0, 1.0);
    const Eigen::Vector3d twice_centre = c.start.p + c.end.p;
    // kappa 1e-2, not 1e-4: with the weaker barrier the waypoints sit so close to a face that
    // the line search stalls before the optimum (symmetric only by the start's symmetry).
    BackendConfig config = converging_config();
    config.barrier_weight = 1e-2;
    const BackendResult r = run(c, config);
    EXPECT_FALSE(r.budget_exhausted);
    ASSERT_EQ(r.status, BackendStatus::kValidated);
    const double total = out_->duration();
    for (double t = 0.0; t <= total; t += 0.05) {
        const Eigen::Vector3d mirrored = twice_centre - out_->position(total - t);
        EXPECT_LT((out_->position(t) - mirrored).norm(), 1e-4) << t;
        EXPECT_LT((out_->velocity(t) - out_->velocity(total - t)).norm(), 1e-3) << t;
    }
}

TEST_F(TrajectoryOptimizerTest, RandomCorridorsAreValidatedOrRejected) {
    Rng rng(99);
    const BackendConfig config;  // the defaults: v_max 4.5, a_max 5, fixed budget
    int validated = 0;
    const int cases = 150;
    for (int k = 0; k < cases; ++k) {
        const CorridorCase c = test::random_corridor(rng, 3 + rng.below(6));
        const BackendResult r = run(c, config);
        ASSERT_NE(r.status, BackendStatus::kBadInput) << to_string(r.bad_input);
        EXPECT_LE(r.split_rounds, config.split_rounds);
        EXPECT_LE(r.evaluations, config.max_evaluations * (config.split_rounds + 1));
        if (r.ok()) {
            ++validated;
            expect_valid(c, config);
        } else {
            EXPECT_TRUE(out_->empty());
            EXPECT_NE(r.failure, ValidationFailure::kNone);
        }
    }
    EXPECT_GE(validated, cases * 95 / 100);
    // Far too aggressive a time weight and no penalties: many fail, and none that fails is
    // handed out.
    BackendConfig aggressive;
    aggressive.time_weight = 5000.0;
    aggressive.speed_penalty_weight = 0.0;
    aggressive.accel_penalty_weight = 0.0;
    aggressive.corridor_penalty_weight = 0.0;
    int failed = 0;
    for (int k = 0; k < 60; ++k) {
        const CorridorCase c = test::random_corridor(rng, 3 + rng.below(6));
        const BackendResult r = run(c, aggressive);
        if (r.ok()) {
            expect_valid(c, aggressive);
        } else {
            ++failed;
            EXPECT_TRUE(out_->empty());
        }
    }
    EXPECT_GT(failed, 0);
}

TEST_F(TrajectoryOptimizerTest, ViolationsAreSplitAway) {
    // Starting sideways across a narrow L with a weak corridor penalty: the first answer leaves
    // the first cube, split pieces (whose new waypoints the barrier holds inside) fix it.
    CorridorCase c = test::l_corridor(4.0, 1.0);
    c.start.v = Eigen::Vector3d(0.0, -1.0, 0.0);
    BackendConfig config;
    config.corridor_penalty_weight = 1.0e3;
    const BackendResult r = run(c, config);
    EXPECT_GE(r.split_rounds, 1);
    EXPECT_GT(r.pieces, static_cast<int>(c.corridor.size()));
    ASSERT_EQ(r.status, BackendStatus::kValidated) << to_string(r.failure);
    expect_valid(c, config);
}

TEST_F(TrajectoryOptimizerTest, FailedValidationIsReportedAndNotReturned) {
    // An obstacle the corridor generator missed: validation must catch it.
    CorridorCase c = test::l_corridor();
    world_.set_free(c.corridor);
    world_.add_blocked(
        Eigen::AlignedBox3d(Eigen::Vector3d(1.5, -1.0, 0.0), Eigen::Vector3d(2.0, 1.0, 2.0)));
    BackendConfig config;
    BackendResult r = optimizer_->optimize(config, world_, c.corridor, c.start, c.end, *out_);
    EXPECT_EQ(r.status, BackendStatus::kValidationFailed);
    EXPECT_EQ(r.failure, ValidationFailure::kCollision);
    EXPECT_TRUE(out_->empty());
    // A start faster than v_max cannot be validated.
    c.start.v = Eigen::Vector3d(3.0, 0.0, 0.0);
    config.max_speed = 2.0;
    r = run(c, config);
    EXPECT_EQ(r.status, BackendStatus::kValidationFailed);
    EXPECT_EQ(r.failure, ValidationFailure::kVelocity);
    EXPECT_TRUE(out_->empty());
}

TEST_F(TrajectoryOptimizerTest, ValidatorChecksBoundaryStates) {
    const CorridorCase c = test::l_corridor();
    ASSERT_TRUE(run(c, BackendConfig()).ok());
    traj::KinematicState moved_end = c.end;
    moved_end.v.x() += 0.01;
    const ValidationReport report =
        validate_trajectory(out_->view(), c.corridor, world_, c.start, moved_end, BackendConfig());
    EXPECT_EQ(report.failure, ValidationFailure::kBoundary);
    const ValidationReport good =
        validate_trajectory(out_->view(), c.corridor, world_, c.start, c.end, BackendConfig());
    EXPECT_TRUE(good.ok());
    EXPECT_GE(good.samples, static_cast<int>(out_->duration() / 0.01));
}

TEST_F(TrajectoryOptimizerTest, BadInputsAreRejected) {
    const CorridorCase good = test::l_corridor();
    const auto expect_bad = [&](const CorridorCase& c, const BackendConfig& config, BadInput why) {
        const BackendResult r = run(c, config);
        EXPECT_EQ(r.status, BackendStatus::kBadInput);
        EXPECT_EQ(r.bad_input, why) << to_string(r.bad_input);
        EXPECT_TRUE(out_->empty());
        EXPECT_EQ(r.evaluations, 0);
    };
    CorridorCase c = good;
    c.corridor.clear();
    expect_bad(c, BackendConfig(), BadInput::kEmptyCorridor);
    c = good;
    c.start.v.y() = std::numeric_limits<double>::quiet_NaN();
    expect_bad(c, BackendConfig(), BadInput::kNotFinite);
    c = good;
    c.start.p.x() = -5.0;
    expect_bad(c, BackendConfig(), BadInput::kStartOutsideCorridor);
    c = good;
    c.end.p.z() = 9.0;
    expect_bad(c, BackendConfig(), BadInput::kEndOutsideCorridor);
    c = good;
    c.corridor[1].translate(Eigen::Vector3d(0.0, 0.0, 5.0));
    expect_bad(c, BackendConfig(), BadInput::kDisjointCubes);
    c = good;
    c.corridor[1].max().y() = c.corridor[1].min().y();
    expect_bad(c, BackendConfig(), BadInput::kInvalidCube);
    c = test::zigzag_corridor(20);
    expect_bad(c, BackendConfig(), BadInput::kTooManyCubes);
    BackendConfig bad;
    bad.sample_step_s = 0.05;  // above the 0.01 s the validation needs
    expect_bad(good, bad, BadInput::kInvalidConfig);
}

TEST_F(TrajectoryOptimizerTest, TinyBudgetIsANormalOutcome) {
    Rng rng(5);
    BackendConfig config;
    config.max_iterations = 2;
    for (int k = 0; k < 20; ++k) {
        const CorridorCase c = test::random_corridor(rng, 5);
        const BackendResult r = run(c, config);
        EXPECT_TRUE(r.budget_exhausted);
        EXPECT_LE(r.iterations, 2 * (config.split_rounds + 1));
        if (r.ok()) expect_valid(c, config);
    }
}

TEST_F(TrajectoryOptimizerTest, DeterministicBitForBit) {
    Rng rng(17);
    const CorridorCase c = test::random_corridor(rng, 6);
    ASSERT_TRUE(run(c, BackendConfig()).ok());
    const Trajectory first = *out_;
    ASSERT_TRUE(run(c, BackendConfig()).ok());
    ASSERT_EQ(first.piece_count(), out_->piece_count());
    for (std::size_t i = 0; i < first.piece_count(); ++i) {
        EXPECT_EQ(first.piece(i).coeffs, out_->piece(i).coeffs);
        EXPECT_EQ(first.piece(i).duration, out_->piece(i).duration);
    }
}

void solve_many_without_heap(int count) {
    auto optimizer = std::make_unique<Optimizer>();
    auto out = std::make_unique<Trajectory>();
    auto world = std::make_unique<BoxWorld>();
    auto c = std::make_unique<CorridorCase>();
    Rng rng(123);
    const BackendConfig config;
    int validated = 0;
    kestrel::test::NoHeapScope guard("back-end solves");
    for (int k = 0; k < count; ++k) {
        *c = test::random_corridor(rng, 3 + rng.below(6));
        world->set_free(c->corridor);
        validated += optimizer->optimize(config, *world, c->corridor, c->start, c->end, *out).ok();
    }
    EXPECT_GE(validated, count * 95 / 100);
}

TEST(TrajectoryOptimizerHeap, NoHeapOverManySolves) { solve_many_without_heap(300); }
TEST(TrajectoryOptimizerHeap, NoHeapOverThousandsOfSolvesSlow) { solve_many_without_heap(3000); }

}  // namespace
}  // namespace kestrel::backend
