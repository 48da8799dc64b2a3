// Recovery attempts of the back-end: trimming the cubes the start / end have already passed, and
// fresh runs with stiffer limit penalties after a rejected answer. The fixtures are two of the
// front end's corridors (search benchmark, medium scenario) that failed on a_max before.
#include <gtest/gtest.h>

#include <memory>

#include "backend/trajectory_optimizer.hpp"
#include "backend_test_support.hpp"
#include "board_config.hpp"

namespace kestrel::backend {
namespace {

using test::BoxWorld;
using test::Corridor;
using test::CorridorCase;
// The capacities the regression cases were found with (sitl / Jetson): with a board's smaller
// ones the first attempt splits into other pieces and the cases change.
using BoardOptimizer = TrajectoryOptimizer<32, 128, 16>;

Eigen::AlignedBox3d box(double x0, double y0, double z0, double x1, double y1, double z1) {
    return Eigen::AlignedBox3d(Eigen::Vector3d(x0, y0, z0), Eigen::Vector3d(x1, y1, z1));
}

traj::KinematicState moving(const Eigen::Vector3d& p, const Eigen::Vector3d& v) {
    traj::KinematicState s;
    s.p = p;
    s.v = v;
    return s;
}

// Search benchmark, medium, case 141: the start already lies in the second cube, 0.09 m from
// the first cube's face it moves towards at 1.2 m/s; holding the first piece in the first cube
// needs about 8 m/s^2 of braking.
CorridorCase start_past_first_cube() {
    CorridorCase c;
    const double z0 = 0.45000000000000007;
    const double z1 = 1.5500000000000003;
    (void)c.corridor.push_back(box(1.0067225861624156, 1.1071593738249819, z0, 1.2942225861624157,
                                   1.5946593738249821, z1));
    (void)c.corridor.push_back(
        box(1.00238730878051, 1.305736821085665, z0, 1.4898873087805102, 1.5932368210856651, z1));
    (void)c.corridor.push_back(box(1.3073821255820552, 1.4065785809967111, z0, 1.9573821255820558,
                                   1.8940785809967113, z1));
    (void)c.corridor.push_back(
        box(1.4055581989401538, 1.4121670919578242, z0, 2.2680581989401545, 2.374667091957825, z1));
    (void)c.corridor.push_back(
        box(1.646513011241606, 1.8021281189652041, z0, 2.7465130112416065, 2.7271281189652044, z1));
    (void)c.corridor.push_back(box(2.1310093605434162, 1.9047188432382167, z0, 3.2310093605434167,
                                   2.8922188432382172, z1));
    (void)c.corridor.push_back(box(3.0092039979467988, 1.9600074317545002, z0, 3.7217039979467992,
                                   3.0600074317545007, z1));
    c.start = moving(Eigen::Vector3d(1.2067225861624158, 1.319659373824982, 1.0),
                     Eigen::Vector3d(1.1782928395976013, 1.2885688962123614, 0.0));
    c.end = moving(Eigen::Vector3d(3.4615225840664356, 2.5189906734147343, 1.0),
                   Eigen::Vector3d(1.7692222588254976, -0.056452575850602371, 0.0));
    return c;
}

// Search benchmark, medium, case 317: entering at 2.8 m/s, the end already in the last-but-one
// cube.
CorridorCase fast_entry() {
    CorridorCase c;
    const double z0 = 0.45000000000000007;
    const double z1 = 1.5500000000000003;
    (void)c.corridor.push_back(box(-6.9822750098848934, 5.5364128072986913, z0, -5.8822750098848973,
                                   6.4989128072986881, z1));
    (void)c.corridor.push_back(box(-7.4557582301771594, 5.6527614544267806, z0, -6.8057582301771617,
                                   6.5902614544267779, z1));
    (void)c.corridor.push_back(box(-7.9339579951090977, 5.908879282017498, z0, -7.0089579951091006,
                                   6.7963792820174955, z1));
    (void)c.corridor.push_back(box(-8.4316922955010725, 5.9095360311664598, z0, -7.3316922955010764,
                                   6.8470360311664571, z1));
    c.start = moving(Eigen::Vector3d(-6.4322750098848953, 6.0864128072986894, 1.0),
                     Eigen::Vector3d(-2.7866746993882634, 0.7256326867462608, 0.0));
    c.end = moving(Eigen::Vector3d(-7.9254843127563905, 6.2729331408095144, 1.0),
                   Eigen::Vector3d(-0.35223655276546739, -0.26466432513664506, 0.0));
    return c;
}

class CorridorRecoveryTest : public ::testing::Test {
  protected:
    BackendResult run(const CorridorCase& c, const BackendConfig& config) {
        world_.set_free(c.corridor);
        return optimizer_->optimize(config, world_, c.corridor, c.start, c.end, *out_);
    }
    void expect_valid(const CorridorCase& c, const BackendConfig& config) {
        expect_valid_answer(*out_, c, config, false);
    }
    BoxWorld world_;
    std::unique_ptr<BoardOptimizer> optimizer_ = std::make_unique<BoardOptimizer>();
    std::unique_ptr<BoardOptimizer::Trajectory> out_ =
        std::make_unique<BoardOptimizer::Trajectory>();
};

TEST(TrimCorridor, DropsOnlyCubesAlreadyPassed) {
    Corridor corridor;
    (void)corridor.push_back(box(0, 0, 0, 2, 1, 1));
    (void)corridor.push_back(box(1, 0, 0, 3, 1, 1));
    (void)corridor.push_back(box(2.5, 0, 0, 5, 1, 1));
    (void)corridor.push_back(box(4, 0, 0, 6, 1, 1));
    Corridor out;
    traj::KinematicState start = moving(Eigen::Vector3d(1.5, 0.5, 0.5), Eigen::Vector3d::Zero());
    traj::KinematicState end = moving(Eigen::Vector3d(4.5, 0.5, 0.5), Eigen::Vector3d::Zero());
    EXPECT_EQ(trim_corridor(corridor, start, end, out), 2u);
    ASSERT_EQ(out.size(), 2u);
    EXPECT_TRUE(out[0].isApprox(corridor[1]));
    EXPECT_TRUE(out[1].isApprox(corridor[2]));

    start.p.x() = 0.5;  // only in the first cube
    end.p.x() = 5.5;    // only in the last
    EXPECT_EQ(trim_corridor(corridor, start, end, out), 0u);
    EXPECT_EQ(out.size(), 4u);

    // Start and end in one cube: one cube is kept.
    start.p.x() = 2.7;
    end.p.x() = 4.8;
    EXPECT_EQ(trim_corridor(corridor, start, end, out), 3u);
    ASSERT_EQ(out.size(), 1u);
    EXPECT_TRUE(out[0].isApprox(corridor[2]));
}

TEST_F(CorridorRecoveryTest, StartPastTheFirstCubeIsRecovered) {
    const CorridorCase c = start_past_first_cube();
    BackendConfig config;  // the schema defaults
    config.recovery_attempts = 0;
    const BackendResult without = run(c, config);
    EXPECT_EQ(without.status, BackendStatus::kValidationFailed);
    EXPECT_EQ(without.failure, ValidationFailure::kAcceleration);
    EXPECT_TRUE(out_->empty());

    config.recovery_attempts = 1;
    const BackendResult with = run(c, config);
    ASSERT_EQ(with.status, BackendStatus::kValidated) << to_string(with.failure);
    EXPECT_EQ(with.recovery_attempts, 1);
    EXPECT_EQ(with.trimmed_cubes, 1);
    expect_valid(c, config);
}

TEST_F(CorridorRecoveryTest, FastEntryIsRecovered) {
    const CorridorCase c = fast_entry();
    BackendConfig config;
    config.recovery_attempts = 0;
    EXPECT_EQ(run(c, config).failure, ValidationFailure::kAcceleration);
    config.recovery_attempts = 1;
    const BackendResult with = run(c, config);
    ASSERT_EQ(with.status, BackendStatus::kValidated) << to_string(with.failure);
    EXPECT_EQ(with.recovery_attempts, 1);
    EXPECT_EQ(with.trimmed_cubes, 1);
    expect_valid(c, config);
}

TEST_F(CorridorRecoveryTest, ValidatedFirstAttemptsAreLeftAlone) {
    BackendConfig config;
    Rng rng(606);
    int validated = 0;
    for (int k = 0; k < 40; ++k) {
        const CorridorCase c = test::random_corridor(rng, 3 + static_cast<std::size_t>(k % 3));
        BackendConfig no_recovery = config;
        no_recovery.recovery_attempts = 0;
        const BackendResult first = run(c, no_recovery);
        const BackendResult r = run(c, config);
        if (first.ok()) {
            ++validated;
            EXPECT_EQ(r.recovery_attempts, 0);
            EXPECT_EQ(r.trimmed_cubes, 0);
            EXPECT_EQ(r.iterations, first.iterations);
            EXPECT_EQ(r.cost, first.cost);
        } else {
            EXPECT_LE(r.recovery_attempts, config.recovery_attempts);
        }
        if (r.ok()) expect_valid(c, config);
    }
    EXPECT_GT(validated, 30);
}

TEST_F(CorridorRecoveryTest, RecoveryIsDeterministic) {
    const CorridorCase c = start_past_first_cube();
    const BackendConfig config;
    const BackendResult a = run(c, config);
    ASSERT_TRUE(a.ok());
    const double ax = out_->position(0.37 * out_->duration()).x();
    const BackendResult b = run(c, config);
    ASSERT_TRUE(b.ok());
    EXPECT_EQ(a.cost, b.cost);
    EXPECT_EQ(a.iterations, b.iterations);
    EXPECT_EQ(ax, out_->position(0.37 * out_->duration()).x());
}

}  // namespace
}  // namespace kestrel::backend
