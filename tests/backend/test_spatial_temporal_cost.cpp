#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "backend/spatial_temporal_cost.hpp"
#include "base/rng.hpp"

namespace kestrel::backend {
namespace {

constexpr std::size_t kCostPieces = 8;

struct Fixture {
    MinimumJerkStorage<kCostPieces> storage;
    MinimumJerk solver{storage.buffers()};
    Eigen::Vector3d q[kCostPieces], gq[kCostPieces];
    double t[kCostPieces], gt[kCostPieces];
    Eigen::AlignedBox3d boxes[kCostPieces];
    traj::KinematicState start, end;
    SpatialTemporalCost make(const CostWeights& w) {
        return SpatialTemporalCost(solver, CostBuffers{q, t, gq, gt}, w);
    }
};

TEST(DurationMap, PositiveInvertibleSmooth) {
    for (double tau = -6.0; tau <= 6.0; tau += 0.37) {
        const double d = duration_from_tau(tau);
        EXPECT_GT(d, 0.0);
        EXPECT_NEAR(tau_from_duration(d), tau, 1e-9 * std::max(1.0, std::abs(tau)));
        const double h = 1e-6;
        const double fd = (duration_from_tau(tau + h) - duration_from_tau(tau - h)) / (2 * h);
        EXPECT_NEAR(duration_derivative(tau), fd, 1e-7 * std::max(1.0, fd));
    }
    // C1 at 0 from both sides; value 1.
    EXPECT_DOUBLE_EQ(duration_from_tau(0.0), 1.0);
    EXPECT_NEAR(duration_derivative(-1e-12), duration_derivative(1e-12), 1e-9);
    EXPECT_LT(duration_from_tau(-100.0), 2e-4);
}

// One piece's sampled penalties: dK/dc and the explicit dK/dT (weights and sample times) against
// fourth-order central differences, with every term active on some samples.
TEST(SampledPenalty, GradientMatchesCentralDifferences) {
    Rng rng(7);
    int active[3] = {0, 0, 0};
    for (int trial = 0; trial < 60; ++trial) {
        // Moderate magnitudes, so round-off of the differences stays far below the tolerance.
        double c[18];
        const double row_scale[6] = {1.0, 2.0, 1.5, 1.0, 0.5, 0.25};
        for (int k = 0; k < 18; ++k) c[k] = row_scale[k / 3] * rng.uniform(-1.0, 1.0);
        const double duration = rng.uniform(0.3, 1.5);
        const Eigen::Vector3d half(rng.uniform(0.3, 1.5), rng.uniform(0.3, 1.5),
                                   rng.uniform(0.3, 1.5));
        const Eigen::AlignedBox3d cube(-half, half);
        SampledPenaltyWeights w;
        w.speed = rng.uniform(0.5, 5.0);
        w.accel = rng.uniform(0.1, 1.0);
        w.corridor = rng.uniform(1.0, 50.0);
        w.speed_limit = rng.uniform(1.0, 3.0);
        w.accel_limit = rng.uniform(2.0, 6.0);
        w.corridor_margin = rng.uniform(0.0, 0.2);
        w.samples_per_piece = 1 + static_cast<int>(rng.below(16));
        // One term per trial: a large speed term would drown the corridor term's differences.
        if (trial % 3 != 0) w.speed = 0.0;
        if (trial % 3 != 1) w.accel = 0.0;
        if (trial % 3 != 2) w.corridor = 0.0;
        const auto value = [&](const double* coeffs, double t) {
            double gc[18] = {};
            double gt = 0.0;
            SampledPenaltyTerms terms;
            add_sampled_penalties(coeffs, t, cube, w, gc, gt, terms);
            return terms.speed + terms.accel + terms.corridor;
        };
        double gc[18] = {};
        double gt = 0.0;
        SampledPenaltyTerms terms;
        add_sampled_penalties(c, duration, cube, w, gc, gt, terms);
        if (terms.speed > 0.0) ++active[0];
        if (terms.accel > 0.0) ++active[1];
        if (terms.corridor > 0.0) ++active[2];
        const double h = 1e-4;
        for (int k = 0; k <= 18; ++k) {
            const auto at = [&](double shift) {
                double shifted[18];
                std::copy(c, c + 18, shifted);
                if (k < 18) shifted[k] += shift;
                return value(shifted, k < 18 ? duration : duration + shift);
            };
            const double fd = (8.0 * (at(h) - at(-h)) - (at(2 * h) - at(-2 * h))) / (12.0 * h);
            const double analytic = k < 18 ? gc[k] : gt;
            EXPECT_LT(std::abs(fd - analytic), 1e-6 * std::max(1.0, std::abs(fd)))
                << "trial " << trial << " k " << k << " fd " << fd << " analytic " << analytic;
        }
    }
    EXPECT_GT(active[0], 10);
    EXPECT_GT(active[1], 10);
    EXPECT_GT(active[2], 10);
}

// Random corridors of boxes with waypoints inside both neighbours, fast enough that the speed
// and acceleration penalties are active: every gradient entry against central differences.
TEST(SpatialTemporalCost, GradientMatchesCentralDifferences) {
    auto f = std::make_unique<Fixture>();
    Rng rng(21);
    int active_speed = 0;
    int active_accel = 0;
    int active_corridor = 0;
    for (int trial = 0; trial < 40; ++trial) {
        const std::size_t m = 1 + static_cast<std::size_t>(rng.below(kCostPieces));
        Eigen::Vector3d centre = Eigen::Vector3d::Zero();
        for (std::size_t i = 0; i < m; ++i) {
            const Eigen::Vector3d half(rng.uniform(0.5, 1.5), rng.uniform(0.5, 1.5),
                                       rng.uniform(0.5, 1.5));
            f->boxes[i] = Eigen::AlignedBox3d(centre - half, centre + half);
            centre += Eigen::Vector3d(rng.uniform(0.5, 1.0), rng.uniform(-0.3, 0.3), 0.0);
        }
        f->start.p = f->boxes[0].center();
        f->start.v = Eigen::Vector3d(rng.uniform(0, 2), rng.uniform(-1, 1), 0.0);
        f->end.p = f->boxes[m - 1].center();
        f->end.v = Eigen::Vector3d(rng.uniform(0, 2), 0.0, 0.0);
        CostWeights w;
        w.time = rng.uniform(1.0, 50.0);
        w.barrier = rng.uniform(0.001, 1.0);
        w.penalty.speed = 10.0;
        w.penalty.accel = 1.0;
        w.penalty.corridor = 100.0;
        w.penalty.speed_limit = 1.0;
        w.penalty.accel_limit = 1.5;
        w.penalty.corridor_margin = 0.3;
        w.penalty.samples_per_piece = 4 + static_cast<int>(rng.below(13));
        SpatialTemporalCost cost = f->make(w);
        cost.set_problem(f->start, f->end, f->boxes, m);
        const std::size_t n = cost.dimension();
        double x[4 * kCostPieces];
        double g[4 * kCostPieces];
        double scratch[4 * kCostPieces];
        for (std::size_t i = 0; i + 1 < m; ++i) {
            const Eigen::AlignedBox3d overlap = f->boxes[i].intersection(f->boxes[i + 1]);
            for (int d = 0; d < 3; ++d) {
                x[3 * i + static_cast<std::size_t>(d)] =
                    overlap.min()(d) + rng.uniform(0.2, 0.8) * overlap.sizes()(d);
            }
        }
        for (std::size_t i = 0; i < m; ++i) x[3 * (m - 1) + i] = rng.uniform(-1.5, 0.5);
        const double value = cost.evaluate(x, g);
        ASSERT_TRUE(std::isfinite(value)) << trial;
        if (cost.terms().speed > 0.0) ++active_speed;
        if (cost.terms().accel > 0.0) ++active_accel;
        if (cost.terms().corridor > 0.0) ++active_corridor;
        EXPECT_NEAR(value, cost.terms().total(), 1e-12 * std::abs(value));
        // Fourth-order central differences: truncation O(h^4), round-off ~ eps |J| / h (the
        // corridor term makes |J| large, so h is not smaller).
        const double h = 3e-4;
        const auto at = [&](std::size_t k, double shift) {
            const double keep = x[k];
            x[k] = keep + shift;
            const double v = cost.evaluate(x, scratch);
            x[k] = keep;
            return v;
        };
        for (std::size_t k = 0; k < n; ++k) {
            const double fd =
                (8.0 * (at(k, h) - at(k, -h)) - (at(k, 2 * h) - at(k, -2 * h))) / (12.0 * h);
            EXPECT_LT(std::abs(fd - g[k]), 1e-6 * std::max(1.0, std::abs(fd)))
                << "trial " << trial << " k " << k << " fd " << fd << " analytic " << g[k];
        }
    }
    EXPECT_GT(active_speed, 10);
    EXPECT_GT(active_accel, 10);
    EXPECT_GT(active_corridor, 10);
}

TEST(SpatialTemporalCost, OutsideTheBarrierIsInfinite) {
    auto f = std::make_unique<Fixture>();
    f->boxes[0] = Eigen::AlignedBox3d(Eigen::Vector3d(-1, -1, -1), Eigen::Vector3d(1, 1, 1));
    f->boxes[1] = Eigen::AlignedBox3d(Eigen::Vector3d(0, -1, -1), Eigen::Vector3d(2, 1, 1));
    f->end.p = Eigen::Vector3d(1.5, 0, 0);
    SpatialTemporalCost cost = f->make(CostWeights());
    cost.set_problem(f->start, f->end, f->boxes, 2);
    ASSERT_EQ(cost.dimension(), 5u);
    double x[5] = {0.5, 0.0, 0.0, 0.0, 0.0};
    double g[5];
    EXPECT_TRUE(std::isfinite(cost.evaluate(x, g)));
    x[0] = -0.1;  // in box 0 but not in box 1
    EXPECT_EQ(cost.evaluate(x, g), std::numeric_limits<double>::infinity());
    x[0] = 0.5;
    x[4] = std::numeric_limits<double>::quiet_NaN();
    EXPECT_EQ(cost.evaluate(x, g), std::numeric_limits<double>::infinity());
}

}  // namespace
}  // namespace kestrel::backend
