#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "backend/banded_lu.hpp"
#include "backend/minimum_jerk.hpp"
#include "base/rng.hpp"

namespace kestrel::backend {
namespace {

constexpr std::size_t kPieces = 8;

struct Jerk {
    MinimumJerkStorage<kPieces> storage;
    MinimumJerk solver{storage.buffers()};
};

traj::KinematicState random_state(Rng& rng, double scale) {
    traj::KinematicState s;
    for (int d = 0; d < 3; ++d) {
        s.p(d) = rng.uniform(-scale, scale);
        s.v(d) = rng.uniform(-1.0, 1.0);
        s.a(d) = rng.uniform(-1.0, 1.0);
    }
    return s;
}

TEST(BandedLu, MatchesDenseSolveForBothOrientations) {
    Rng rng(3);
    const std::size_t n = 20;
    const std::size_t lower = 3;
    const std::size_t upper = 2;
    double storage[n * (lower + upper + 1)];
    BandedLu lu(storage, n, lower, upper);
    ASSERT_TRUE(lu.reset(n));
    Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(n, n);
    for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t j = (i > lower ? i - lower : 0); j <= std::min(n - 1, i + upper); ++j) {
            const double v = (i == j ? 6.0 : 0.0) + rng.uniform(-1.0, 1.0);
            lu.at(i, j) = v;
            dense(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = v;
        }
    }
    ASSERT_TRUE(lu.factorize());
    Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> b(n, 3);
    for (Eigen::Index k = 0; k < b.size(); ++k) b.data()[k] = rng.uniform(-1.0, 1.0);
    Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> x = b;
    lu.solve(x.data());
    EXPECT_LT((dense * x - b).norm(), 1e-12);
    x = b;
    lu.solve_transposed(x.data());
    EXPECT_LT((dense.transpose() * x - b).norm(), 1e-12);
    EXPECT_FALSE(lu.reset(n + 1));
}

TEST(MinimumJerk, MeetsBoundaryWaypointsAndC4Continuity) {
    auto j = std::make_unique<Jerk>();
    Rng rng(11);
    const traj::KinematicState start = random_state(rng, 1.0);
    const traj::KinematicState end = random_state(rng, 5.0);
    Eigen::Vector3d waypoints[4];
    double durations[5];
    for (auto& w : waypoints) w = random_state(rng, 3.0).p;
    for (double& t : durations) t = rng.uniform(0.3, 2.0);
    ASSERT_TRUE(j->solver.solve(start, end, waypoints, durations, 5));
    const auto p0 = j->solver.piece(0);
    EXPECT_LT((p0.position(0) - start.p).norm(), 1e-12);
    EXPECT_LT((p0.velocity(0) - start.v).norm(), 1e-12);
    EXPECT_LT((p0.acceleration(0) - start.a).norm(), 1e-12);
    const auto p4 = j->solver.piece(4);
    EXPECT_LT((p4.position(p4.duration) - end.p).norm(), 1e-9);
    EXPECT_LT((p4.velocity(p4.duration) - end.v).norm(), 1e-9);
    EXPECT_LT((p4.acceleration(p4.duration) - end.a).norm(), 1e-9);
    for (std::size_t i = 0; i < 4; ++i) {
        const auto a = j->solver.piece(i);
        const auto b = j->solver.piece(i + 1);
        const double t = a.duration;
        EXPECT_LT((a.position(t) - waypoints[i]).norm(), 1e-9);
        EXPECT_LT((a.position(t) - b.position(0)).norm(), 1e-9);
        EXPECT_LT((a.velocity(t) - b.velocity(0)).norm(), 1e-9);
        EXPECT_LT((a.acceleration(t) - b.acceleration(0)).norm(), 1e-9);
        EXPECT_LT((a.jerk(t) - b.jerk(0)).norm(), 1e-8);
        // Snap: 24 c4 + 120 c5 t.
        const Eigen::RowVector3d snap_a = 24.0 * a.coeffs.row(4) + 120.0 * t * a.coeffs.row(5);
        const Eigen::RowVector3d snap_b = 24.0 * b.coeffs.row(4);
        EXPECT_LT((snap_a - snap_b).norm(), 1e-7);
    }
}

TEST(MinimumJerk, RestToRestMatchesTheAnalyticQuintic) {
    auto j = std::make_unique<Jerk>();
    traj::KinematicState start;
    traj::KinematicState end;
    end.p = Eigen::Vector3d(3.0, -1.0, 0.5);
    const double total = 2.4;
    const auto analytic = [&](double t) {
        const double s = t / total;
        return Eigen::Vector3d(end.p * (10 * s * s * s - 15 * s * s * s * s + 6 * std::pow(s, 5)));
    };
    // One piece, then three pieces whose waypoints lie on the same quintic: C4 pieces through
    // points of one quintic are that quintic, so both give the same trajectory and energy.
    ASSERT_TRUE(j->solver.solve(start, end, nullptr, &total, 1));
    const double length2 = end.p.squaredNorm();
    EXPECT_NEAR(j->solver.jerk_energy(), 720.0 * length2 / std::pow(total, 5), 1e-9);
    for (double t = 0.0; t <= total; t += 0.1) {
        EXPECT_LT((j->solver.piece(0).position(t) - analytic(t)).norm(), 1e-12);
    }
    const double durations[3] = {0.5, 1.1, 0.8};
    const Eigen::Vector3d waypoints[2] = {analytic(0.5), analytic(1.6)};
    ASSERT_TRUE(j->solver.solve(start, end, waypoints, durations, 3));
    EXPECT_NEAR(j->solver.jerk_energy(), 720.0 * length2 / std::pow(total, 5), 1e-9);
    EXPECT_LT((j->solver.piece(1).position(0.3) - analytic(0.8)).norm(), 1e-10);
    EXPECT_LT(
        (j->solver.piece(2).velocity(0.4) - (analytic(2.0 + 1e-6) - analytic(2.0 - 1e-6)) / 2e-6)
            .norm(),
        1e-6);
}

TEST(MinimumJerk, RejectsBadDurationsAndCapacity) {
    auto j = std::make_unique<Jerk>();
    traj::KinematicState s;
    const Eigen::Vector3d w[kPieces] = {};
    double durations[kPieces + 1];
    for (double& t : durations) t = 1.0;
    EXPECT_FALSE(j->solver.solve(s, s, w, durations, 0));
    EXPECT_FALSE(j->solver.solve(s, s, w, durations, kPieces + 1));
    durations[2] = 0.0;
    EXPECT_FALSE(j->solver.solve(s, s, w, durations, 4));
    durations[2] = std::nan("");
    EXPECT_FALSE(j->solver.solve(s, s, w, durations, 4));
    EXPECT_EQ(j->solver.piece_count(), 0u);
}

TEST(MinimumJerk, EnergyGradientMatchesCentralDifferences) {
    auto j = std::make_unique<Jerk>();
    Rng rng(5);
    for (int trial = 0; trial < 20; ++trial) {
        const std::size_t m = 1 + static_cast<std::size_t>(rng.below(kPieces));
        const traj::KinematicState start = random_state(rng, 1.0);
        const traj::KinematicState end = random_state(rng, 4.0);
        Eigen::Vector3d q[kPieces];
        double t[kPieces];
        for (std::size_t i = 0; i + 1 < m; ++i) q[i] = random_state(rng, 3.0).p;
        for (std::size_t i = 0; i < m; ++i) t[i] = rng.uniform(0.4, 2.0);
        ASSERT_TRUE(j->solver.solve(start, end, q, t, m));
        Eigen::Vector3d gq[kPieces];
        double gt[kPieces];
        const double energy = j->solver.jerk_energy_gradient(gq, gt);
        EXPECT_NEAR(energy, j->solver.jerk_energy(), 1e-12 * std::abs(energy));
        const auto energy_at = [&]() {
            EXPECT_TRUE(j->solver.solve(start, end, q, t, m));
            return j->solver.jerk_energy();
        };
        const double h = 1e-5;
        for (std::size_t i = 0; i + 1 < m; ++i) {
            for (int d = 0; d < 3; ++d) {
                const double keep = q[i](d);
                q[i](d) = keep + h;
                const double up = energy_at();
                q[i](d) = keep - h;
                const double down = energy_at();
                q[i](d) = keep;
                const double fd = (up - down) / (2 * h);
                EXPECT_LT(std::abs(fd - gq[i](d)), 1e-6 * std::max(1.0, std::abs(fd))) << trial;
            }
        }
        for (std::size_t i = 0; i < m; ++i) {
            const double keep = t[i];
            t[i] = keep + h;
            const double up = energy_at();
            t[i] = keep - h;
            const double down = energy_at();
            t[i] = keep;
            const double fd = (up - down) / (2 * h);
            EXPECT_LT(std::abs(fd - gt[i]), 1e-6 * std::max(1.0, std::abs(fd)))
                << trial << " " << i;
        }
    }
}

}  // namespace
}  // namespace kestrel::backend
