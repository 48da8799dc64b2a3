// Brakes: the path brake slows down along a curving trajectory where the straight brake leaves
// it into an obstacle; it starts from the path's own state, ends at rest, stays on the path and
// within the limit, and reports when the path is too short for it.
#include <gtest/gtest.h>

#include <cmath>

#include "alloc_guard.hpp"
#include "tracker/braking.hpp"
#include "traj/boundary_quintic.hpp"
#include "traj/piecewise_trajectory.hpp"

namespace kestrel::tracker::test {
namespace {

// Free everywhere in a large arena except inside one box.
class OneBoxMap final : public map::OccupancyQuery {
  public:
    explicit OneBoxMap(const Eigen::AlignedBox3d& box) : box_(box) {}
    double resolution() const override { return 0.1; }
    Eigen::AlignedBox3d bounds() const override {
        return Eigen::AlignedBox3d(Eigen::Vector3d(-20, -20, 0), Eigen::Vector3d(20, 20, 4));
    }
    bool is_free(const Eigen::Vector3d& p) const override {
        return bounds().contains(p) && !box_.contains(p);
    }
    bool is_box_free(const Eigen::AlignedBox3d& box) const override {
        return bounds().contains(box) && !box_.intersects(box);
    }

  private:
    Eigen::AlignedBox3d box_;
};

constexpr double kRadius = 3.0;  // a left turn about (0, kRadius) at 1 m height
constexpr double kSpeed = 2.5;

traj::KinematicState on_circle(double t) {
    const double angle = kSpeed * t / kRadius;
    const double rate = kSpeed / kRadius;
    traj::KinematicState s;
    s.p = Eigen::Vector3d(kRadius * std::sin(angle), kRadius * (1.0 - std::cos(angle)), 1.0);
    s.v = Eigen::Vector3d(kSpeed * std::cos(angle), kSpeed * std::sin(angle), 0.0);
    s.a = Eigen::Vector3d(-kSpeed * rate * std::sin(angle), kSpeed * rate * std::cos(angle), 0.0);
    return s;
}

// The turn as 0.1 s quintics through exact circle states (1.5 s, still moving at its end).
traj::PiecewiseTrajectory<16> turn(int pieces = 15) {
    traj::PiecewiseTrajectory<16> out;
    for (int i = 0; i < pieces; ++i) {
        const traj::PolynomialPiece piece =
            traj::boundary_quintic(on_circle(0.1 * i), on_circle(0.1 * (i + 1)), 0.1);
        EXPECT_TRUE(out.push_back(piece.coeffs, piece.duration));
    }
    return out;
}

double brake_duration(const PathBrake& brake) {
    double total = 0.0;
    for (int i = 0; i < brake.piece_count; ++i) total += brake.pieces[i].duration;
    return total;
}

template <typename Visit>
void sample_brake(const PathBrake& brake, double step, Visit&& visit) {
    for (int i = 0; i < brake.piece_count; ++i) {
        const traj::PolynomialPiece& piece = brake.pieces[i];
        for (double t = 0.0; t <= piece.duration + 1.0e-12; t += step) visit(piece.state(t));
    }
}

TEST(PathBrake, SlowsDownAlongACurveWhereTheStraightBrakeIsBlocked) {
    const traj::PiecewiseTrajectory<16> path = turn();
    const double from_time = 0.2;
    const traj::KinematicState start = path.state(from_time);
    // Straight on from the start: the box sits where the straight brakes run, outside the turn.
    const OneBoxMap map(
        Eigen::AlignedBox3d(Eigen::Vector3d(1.4, -1.0, 0.0), Eigen::Vector3d(3.0, 0.3, 3.0)));
    const BrakeConfig config;
    ASSERT_FALSE(plan_brake(start, map, config).ok());

    const PathBrake brake = plan_path_brake(path.view(), from_time, map, config);
    ASSERT_TRUE(brake.ok());
    EXPECT_EQ(brake.blocked, 0);
    EXPECT_GT(brake.samples, 0);
    const traj::KinematicState first = brake.pieces[0].state(0.0);
    EXPECT_LT((first.p - start.p).norm(), 1.0e-9);
    EXPECT_LT((first.v - start.v).norm(), 1.0e-9);
    EXPECT_LT((first.a - start.a).norm(), 1.0e-9);
    const traj::KinematicState last =
        brake.pieces[brake.piece_count - 1].state(brake.pieces[brake.piece_count - 1].duration);
    EXPECT_LT(last.v.norm(), 1.0e-9);
    EXPECT_LT(last.a.norm(), 1.0e-9);
    // Half its duration of the path's time: the gentle brake, from the path's speed.
    const double gentle = 1.5 * kSpeed / config.brake_accel;
    EXPECT_NEAR(brake_duration(brake), gentle, 1.0e-9);
    EXPECT_LT((last.p - path.position(from_time + 0.5 * gentle)).norm(), 1.0e-9);

    double previous_speed = kSpeed + 1.0e-6;
    sample_brake(brake, 0.005, [&](const traj::KinematicState& s) {
        const double off_path =
            std::abs((s.p.head<2>() - Eigen::Vector2d(0.0, kRadius)).norm() - kRadius);
        EXPECT_LT(off_path, 0.005);
        EXPECT_LE(s.a.norm(), config.max_accel + 1.0e-6);
        EXPECT_TRUE(map.is_free(s.p));
        EXPECT_LE(s.v.norm(), previous_speed + 0.02);  // slows down all the way
        previous_speed = std::min(previous_speed, s.v.norm());
    });
}

TEST(PathBrake, APathThatEndsMovingTooSoonHasNone) {
    const traj::PiecewiseTrajectory<16> path = turn();
    const OneBoxMap map(
        Eigen::AlignedBox3d(Eigen::Vector3d(10, 10, 0), Eigen::Vector3d(11, 11, 1)));
    // 0.1 s of path left at 2.5 m/s: even the hardest brake (0.75 s) needs 0.375 s of it.
    const PathBrake brake = plan_path_brake(path.view(), 1.4, map, BrakeConfig());
    EXPECT_EQ(brake.piece_count, 0);
    EXPECT_FALSE(brake.ok());
    // With room to stop on it, the same path has one.
    EXPECT_TRUE(plan_path_brake(path.view(), 0.5, map, BrakeConfig()).ok());
}

TEST(PathBrake, APathThatEndsAtRestIsHeldAtItsEnd) {
    traj::KinematicState from;
    from.p = Eigen::Vector3d(0.0, 0.0, 1.0);
    from.v = Eigen::Vector3d(1.0, 0.0, 0.0);
    traj::KinematicState to;
    to.p = Eigen::Vector3d(0.5, 0.0, 1.0);
    const traj::PolynomialPiece stop = traj::boundary_quintic(from, to, 1.0);
    traj::PiecewiseTrajectory<2> path;
    ASSERT_TRUE(path.push_back(stop.coeffs, stop.duration));
    const OneBoxMap map(
        Eigen::AlignedBox3d(Eigen::Vector3d(10, 10, 0), Eigen::Vector3d(11, 11, 1)));
    // 0.05 s before the end the shortest brake (0.3 s) would cover 0.15 s: past the end.
    const PathBrake brake = plan_path_brake(path.view(), 0.95, map, BrakeConfig());
    ASSERT_TRUE(brake.ok());
    double furthest = 0.0;
    sample_brake(brake, 0.005,
                 [&](const traj::KinematicState& s) { furthest = std::max(furthest, s.p.x()); });
    EXPECT_LE(furthest, to.p.x() + 1.0e-9);
    const traj::PolynomialPiece& last = brake.pieces[brake.piece_count - 1];
    EXPECT_LT((last.position(last.duration) - to.p).norm(), 1.0e-9);
}

TEST(PathBrake, BlockedEverywhereItReportsTheHardestWithItsBlockedSamples) {
    const traj::PiecewiseTrajectory<16> path = turn();
    const OneBoxMap map(Eigen::AlignedBox3d(Eigen::Vector3d(-5, -5, 0), Eigen::Vector3d(5, 5, 3)));
    const BrakeConfig config;
    const PathBrake brake = plan_path_brake(path.view(), 0.2, map, config);
    EXPECT_FALSE(brake.ok());
    ASSERT_EQ(brake.piece_count, kPathBrakePieces);
    EXPECT_NEAR(brake_duration(brake), 1.5 * kSpeed / config.max_accel, 1.0e-9);
    int own_samples = 0;
    for (int i = 0; i < brake.piece_count; ++i) {
        own_samples +=
            static_cast<int>(std::ceil(brake.pieces[i].duration / config.check_step_s)) + 1;
    }
    EXPECT_EQ(brake.blocked, own_samples);
    EXPECT_GT(brake.samples, own_samples);  // every candidate was tried
}

// The brake runs in the plan task's steady state (an emergency, HOLD): its worst case, every
// candidate of the straight brake, the brake after the end and the path brake tried, must not
// touch the heap.
TEST(ChooseBrake, TryingEveryBrakeTouchesNoHeap) {
    const traj::PiecewiseTrajectory<16> path = turn();
    const OneBoxMap map(Eigen::AlignedBox3d(Eigen::Vector3d(-5, -5, 0), Eigen::Vector3d(5, 5, 3)));
    const traj::KinematicState from = path.state(0.2);
    BrakeChoice choice;
    {
        const kestrel::test::NoHeapScope no_heap("choose_brake");
        choice = choose_brake(from, path.view(), 0.2, map, BrakeConfig());
    }
    EXPECT_FALSE(choice.verified);
    EXPECT_EQ(choice.along.piece_count, kPathBrakePieces) << "the path brake was tried";
}

TEST(ChooseBrake, TheStraightBrakeWhenItIsFreeWithoutTryingThePath) {
    const traj::PiecewiseTrajectory<16> path = turn();
    const OneBoxMap map(
        Eigen::AlignedBox3d(Eigen::Vector3d(10, 10, 0), Eigen::Vector3d(11, 11, 1)));
    const BrakeChoice choice = choose_brake(path.state(0.2), path.view(), 0.2, map, BrakeConfig());
    EXPECT_TRUE(choice.verified);
    EXPECT_FALSE(choice.use_path);
    EXPECT_EQ(choice.along.piece_count, 0);
    EXPECT_EQ(choice.samples, choice.straight.samples);
}

TEST(ChooseBrake, ThePathAndTheBrakeAfterItsMovingEndWhenStraightOnIsBlocked) {
    // 0.3 s of the turn left: too little for any brake on it alone, enough with the brake that
    // follows its end. The box (as in the first test) is where every straight brake runs.
    const traj::PiecewiseTrajectory<16> path = turn(5);
    const double from_time = 0.2;
    const traj::KinematicState start = path.state(from_time);
    const OneBoxMap map(
        Eigen::AlignedBox3d(Eigen::Vector3d(1.4, -1.0, 0.0), Eigen::Vector3d(3.0, 0.3, 3.0)));
    const BrakeConfig config;
    ASSERT_EQ(plan_path_brake(path.view(), from_time, map, config).piece_count, 0);
    const BrakeChoice choice = choose_brake(start, path.view(), from_time, map, config);
    ASSERT_FALSE(choice.straight.ok());
    EXPECT_TRUE(choice.verified);
    EXPECT_TRUE(choice.use_path);
    EXPECT_TRUE(choice.along.ok());
    EXPECT_GT(choice.samples, choice.straight.samples + choice.along.samples);  // the end brake
    const traj::PolynomialPiece& last = choice.along.pieces[choice.along.piece_count - 1];
    EXPECT_LT(last.velocity(last.duration).norm(), 1.0e-9);
    // Past the turn's end it runs on along the end's direction, beyond the turn's last point.
    const traj::KinematicState end = path.state(path.duration());
    EXPECT_GT((last.position(last.duration) - end.p).dot(end.v), 0.0);
}

TEST(ChooseBrake, WhenNeitherIsFreeTheOneLessOutsideFreeSpace) {
    const traj::PiecewiseTrajectory<16> path = turn();
    const double from_time = 0.2;
    const traj::KinematicState start = path.state(from_time);
    const BrakeConfig config;
    // The vehicle starts inside a box: the turn leaves it sooner than any straight brake.
    const OneBoxMap long_box(
        Eigen::AlignedBox3d(Eigen::Vector3d(0.4, -1.0, 0.0), Eigen::Vector3d(3.0, 0.2, 3.0)));
    const BrakeChoice out_sooner = choose_brake(start, path.view(), from_time, long_box, config);
    ASSERT_FALSE(out_sooner.verified);
    EXPECT_LT(out_sooner.along.blocked, out_sooner.straight.blocked);
    EXPECT_TRUE(out_sooner.use_path);
    // A short box across x: the straight brake crosses it sooner than the bending turn.
    const OneBoxMap short_box(
        Eigen::AlignedBox3d(Eigen::Vector3d(0.3, -1.0, 0.0), Eigen::Vector3d(0.9, 1.5, 3.0)));
    const BrakeChoice straight_out = choose_brake(start, path.view(), from_time, short_box, config);
    ASSERT_FALSE(straight_out.verified);
    EXPECT_GT(straight_out.along.blocked, straight_out.straight.blocked);
    EXPECT_FALSE(straight_out.use_path);
}

}  // namespace
}  // namespace kestrel::tracker::test
