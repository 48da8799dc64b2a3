#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "traj/piecewise_trajectory.hpp"

namespace kestrel::traj {
namespace {

// x(t) = 1 + 2t + 3t^2 + 4t^3 + 5t^4 + 6t^5, y = -x, z = t.
PieceCoefficients sample_coefficients() {
    PieceCoefficients c = PieceCoefficients::Zero();
    for (int k = 0; k < 6; ++k) {
        c(k, 0) = k + 1.0;
        c(k, 1) = -(k + 1.0);
    }
    c(1, 2) = 1.0;
    return c;
}

TEST(PolynomialPiece, EvaluatesPositionAndDerivatives) {
    PolynomialPiece piece;
    piece.coeffs = sample_coefficients();
    piece.duration = 2.0;
    const double t = 0.7;
    const double x =
        1 + 2 * t + 3 * t * t + 4 * t * t * t + 5 * std::pow(t, 4) + 6 * std::pow(t, 5);
    const double v = 2 + 6 * t + 12 * t * t + 20 * std::pow(t, 3) + 30 * std::pow(t, 4);
    const double a = 6 + 24 * t + 60 * t * t + 120 * std::pow(t, 3);
    const double j = 24 + 120 * t + 360 * t * t;
    EXPECT_NEAR(piece.position(t).x(), x, 1e-12);
    EXPECT_NEAR(piece.position(t).y(), -x, 1e-12);
    EXPECT_NEAR(piece.position(t).z(), t, 1e-12);
    EXPECT_NEAR(piece.velocity(t).x(), v, 1e-12);
    EXPECT_NEAR(piece.velocity(t).z(), 1.0, 1e-12);
    EXPECT_NEAR(piece.acceleration(t).x(), a, 1e-12);
    EXPECT_NEAR(piece.acceleration(t).z(), 0.0, 1e-12);
    EXPECT_NEAR(piece.jerk(t).x(), j, 1e-12);
    const KinematicState s = piece.state(t);
    EXPECT_EQ(s.p, piece.position(t));
    EXPECT_EQ(s.v, piece.velocity(t));
    EXPECT_EQ(s.a, piece.acceleration(t));
}

// Two pieces of one cubic x = t^3 split at t = 1: the second piece in local time s = t - 1.
PiecewiseTrajectory<4> split_cubic() {
    PiecewiseTrajectory<4> traj;
    PieceCoefficients first = PieceCoefficients::Zero();
    first(3, 0) = 1.0;
    PieceCoefficients second = PieceCoefficients::Zero();  // (s + 1)^3
    second(0, 0) = 1.0;
    second(1, 0) = 3.0;
    second(2, 0) = 3.0;
    second(3, 0) = 1.0;
    EXPECT_TRUE(traj.push_back(first, 1.0));
    EXPECT_TRUE(traj.push_back(second, 1.5));
    return traj;
}

TEST(PiecewiseTrajectory, LocatesPiecesAndClampsTime) {
    const PiecewiseTrajectory<4> traj = split_cubic();
    EXPECT_EQ(traj.piece_count(), 2u);
    EXPECT_DOUBLE_EQ(traj.duration(), 2.5);
    for (double t : {0.0, 0.3, 1.0, 1.2, 2.5}) {
        EXPECT_NEAR(traj.position(t).x(), t * t * t, 1e-12) << t;
        EXPECT_NEAR(traj.velocity(t).x(), 3 * t * t, 1e-12) << t;
        EXPECT_NEAR(traj.acceleration(t).x(), 6 * t, 1e-12) << t;
        EXPECT_NEAR(traj.jerk(t).x(), 6.0, 1e-12) << t;
    }
    EXPECT_EQ(traj.position(-1.0), traj.position(0.0));
    EXPECT_EQ(traj.position(9.0), traj.position(2.5));
    EXPECT_EQ(traj.position(std::numeric_limits<double>::quiet_NaN()), traj.position(0.0));
}

TEST(PiecewiseTrajectory, TruncatingKeepsTheSameMotionUpToTheCut) {
    // split_cubic: x = t^3 in two pieces, [0, 1] and [1, 2.5].
    PiecewiseTrajectory<4> late = split_cubic();
    late.truncate(2.0);  // inside the second piece
    EXPECT_EQ(late.piece_count(), 2u);
    EXPECT_DOUBLE_EQ(late.duration(), 2.0);
    EXPECT_NEAR(late.position(2.0).x(), 8.0, 1e-12);
    EXPECT_NEAR(late.velocity(1.5).x(), 3 * 1.5 * 1.5, 1e-12);

    PiecewiseTrajectory<4> boundary = split_cubic();
    boundary.truncate(1.0);  // exactly at the join: the second piece goes
    EXPECT_EQ(boundary.piece_count(), 1u);
    EXPECT_DOUBLE_EQ(boundary.duration(), 1.0);

    PiecewiseTrajectory<4> early = split_cubic();
    early.truncate(0.5);
    EXPECT_EQ(early.piece_count(), 1u);
    EXPECT_NEAR(early.position(9.0).x(), 0.125, 1e-12);  // holds the cut's end

    PiecewiseTrajectory<4> whole = split_cubic();
    whole.truncate(2.5);
    whole.truncate(7.0);
    whole.truncate(std::numeric_limits<double>::quiet_NaN());
    EXPECT_EQ(whole.piece_count(), 2u);
    EXPECT_DOUBLE_EQ(whole.duration(), 2.5);

    PiecewiseTrajectory<4> none = split_cubic();
    none.truncate(0.0);
    EXPECT_TRUE(none.empty());
}

TEST(PiecewiseTrajectory, RejectsBadPiecesAndRespectsCapacity) {
    PiecewiseTrajectory<2> traj;
    const PieceCoefficients c = sample_coefficients();
    EXPECT_FALSE(traj.push_back(c, 0.0));
    EXPECT_FALSE(traj.push_back(c, -1.0));
    EXPECT_FALSE(traj.push_back(c, std::numeric_limits<double>::infinity()));
    PieceCoefficients bad = c;
    bad(2, 1) = std::numeric_limits<double>::quiet_NaN();
    EXPECT_FALSE(traj.push_back(bad, 1.0));
    EXPECT_TRUE(traj.push_back(c, 1.0));
    EXPECT_TRUE(traj.push_back(c, 1.0));
    EXPECT_FALSE(traj.push_back(c, 1.0));
    EXPECT_EQ(traj.piece_count(), 2u);
    traj.clear();
    EXPECT_TRUE(traj.empty());
}

TEST(PiecewiseTrajectory, SamplingCoversStartEndAndStep) {
    const PiecewiseTrajectory<4> traj = split_cubic();
    double last_t = -1.0;
    double max_gap = 0.0;
    std::size_t last_piece = 0;
    const std::size_t n =
        traj.sample(0.01, 100000, [&](double t, std::size_t piece, const KinematicState& s) {
            if (last_t >= 0.0) max_gap = std::max(max_gap, t - last_t);
            EXPECT_GE(piece, last_piece);
            last_piece = piece;
            EXPECT_NEAR(s.p.x(), t * t * t, 1e-9);
            last_t = t;
            return true;
        });
    EXPECT_EQ(n, 251u);
    EXPECT_DOUBLE_EQ(last_t, 2.5);
    EXPECT_LE(max_gap, 0.01 + 1e-12);
    EXPECT_EQ(last_piece, 1u);
    // Budget and early stop.
    EXPECT_EQ(
        traj.sample(0.01, 10, [](double, std::size_t, const KinematicState&) { return true; }),
        10u);
    EXPECT_EQ(traj.sample(0.01, 100,
                          [](double t, std::size_t, const KinematicState&) { return t < 0.05; }),
              6u);
    EXPECT_EQ(
        traj.sample(0.0, 100, [](double, std::size_t, const KinematicState&) { return true; }), 0u);
    PiecewiseTrajectory<4> empty;
    EXPECT_EQ(
        empty.sample(0.01, 100, [](double, std::size_t, const KinematicState&) { return true; }),
        0u);
}

}  // namespace
}  // namespace kestrel::traj
