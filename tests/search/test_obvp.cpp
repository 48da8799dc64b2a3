#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "base/rng.hpp"
#include "search/obvp.hpp"
#include "search/polynomial_roots.hpp"

namespace kestrel::search {
namespace {

Eigen::Vector3d random_vector(Rng& rng, double scale) {
    return Eigen::Vector3d(rng.uniform(-scale, scale), rng.uniform(-scale, scale),
                           rng.uniform(-scale, scale));
}

TEST(PolynomialRoots, CubicFromKnownRoots) {
    Rng rng(1);
    for (int trial = 0; trial < 500; ++trial) {
        const double a = rng.uniform(-5, 5), b = rng.uniform(-5, 5), c = rng.uniform(-5, 5);
        const double k = rng.uniform(0.5, 3.0);
        // k (x - a)(x - b)(x - c)
        double roots[3];
        const int n =
            solve_cubic(k, -k * (a + b + c), k * (a * b + b * c + a * c), -k * a * b * c, roots);
        ASSERT_GE(n, 1);
        for (double expected : {a, b, c}) {
            double nearest = 1e9;
            for (int i = 0; i < n; ++i) nearest = std::min(nearest, std::fabs(roots[i] - expected));
            // Near-double roots may come back as one real root (the discriminant's sign is
            // round-off): accept when two of the expected roots nearly coincide.
            const bool close_pair =
                std::fabs(a - b) < 1e-3 || std::fabs(b - c) < 1e-3 || std::fabs(a - c) < 1e-3;
            if (!close_pair) {
                EXPECT_LT(nearest, 1e-6) << a << " " << b << " " << c;
            }
        }
    }
}

TEST(PolynomialRoots, DepressedQuarticFromKnownRoots) {
    Rng rng(2);
    for (int trial = 0; trial < 500; ++trial) {
        // Roots a, b, c, -(a + b + c) make the cubic term vanish.
        const double a = rng.uniform(-4, 4), b = rng.uniform(-4, 4), c = rng.uniform(-4, 4);
        const double d = -(a + b + c);
        const double p = a * b + a * c + a * d + b * c + b * d + c * d;
        const double q = -(a * b * c + a * b * d + a * c * d + b * c * d);
        const double r = a * b * c * d;
        double roots[4];
        const int n = solve_depressed_quartic(p, q, r, roots);
        ASSERT_GE(n, 2);
        for (int i = 0; i < n; ++i) {
            const double x = roots[i];
            const double residual = ((x * x + p) * x + q) * x + r;
            EXPECT_LT(std::fabs(residual), 1e-6 * (1.0 + std::fabs(p) * x * x + std::fabs(r)));
        }
    }
}

// Numeric reference: log-spaced scan of J(T), then golden-section refinement.
ObvpCost numeric_minimum(const Eigen::Vector3d& p0, const Eigen::Vector3d& v0,
                         const Eigen::Vector3d& p1, const Eigen::Vector3d& v1, double rho) {
    const auto cost = [&](double t) { return obvp_cost_at(p0, v0, p1, v1, rho, t); };
    const int n = 4000;
    double best_t = 1e-3, best = cost(best_t);
    for (int i = 0; i <= n; ++i) {
        const double t = 1e-3 * std::pow(1e5, double(i) / n);
        const double j = cost(t);
        if (j < best) best = j, best_t = t;
    }
    double lo = best_t / 1.01, hi = best_t * 1.01;
    const double g = (std::sqrt(5.0) - 1.0) / 2.0;
    for (int i = 0; i < 200; ++i) {
        const double m1 = hi - g * (hi - lo), m2 = lo + g * (hi - lo);
        if (cost(m1) < cost(m2)) {
            hi = m2;
        } else {
            lo = m1;
        }
    }
    const double t = 0.5 * (lo + hi);
    return {cost(t), t};
}

TEST(Obvp, CostAndTimeMatchNumericMinimizationOnRandomStates) {
    Rng rng(3);
    for (int trial = 0; trial < 300; ++trial) {
        const Eigen::Vector3d p0 = random_vector(rng, 5.0), p1 = random_vector(rng, 5.0);
        const Eigen::Vector3d v0 = random_vector(rng, 3.0), v1 = random_vector(rng, 3.0);
        const double rho = rng.uniform(0.1, 10.0);
        const ObvpCost closed = obvp_min_cost(p0, v0, p1, v1, rho);
        const ObvpCost numeric = numeric_minimum(p0, v0, p1, v1, rho);
        EXPECT_NEAR(closed.cost, numeric.cost, 1e-7 * (1.0 + numeric.cost)) << trial;
        EXPECT_LE(closed.cost, numeric.cost * (1.0 + 1e-9) + 1e-12) << trial;
        EXPECT_NEAR(closed.duration, numeric.duration, 1e-3 * numeric.duration) << trial;
    }
}

TEST(Obvp, DegenerateStates) {
    const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
    const ObvpCost same = obvp_min_cost(zero, zero, zero, zero, 1.0);
    EXPECT_EQ(same.cost, 0.0);
    EXPECT_EQ(same.duration, 0.0);
    // Same place, moving: J = rho T + a / T with a = 4 |v|^2 * 3 for v0 = v1.
    const Eigen::Vector3d v(1.0, 0.0, 0.0);
    const ObvpCost hover = obvp_min_cost(zero, v, zero, v, 2.0);
    EXPECT_NEAR(hover.duration, std::sqrt(12.0 / 2.0), 1e-12);
    EXPECT_NEAR(hover.cost, 2.0 * std::sqrt(12.0 * 2.0), 1e-12);
}

TEST(Obvp, InputReachesTheEndStateWithTheStatedCost) {
    Rng rng(4);
    for (int trial = 0; trial < 50; ++trial) {
        const Eigen::Vector3d p0 = random_vector(rng, 5.0), p1 = random_vector(rng, 5.0);
        const Eigen::Vector3d v0 = random_vector(rng, 3.0), v1 = random_vector(rng, 3.0);
        const double rho = 1.0;
        const ObvpCost best = obvp_min_cost(p0, v0, p1, v1, rho);
        const ObvpInput u = obvp_input(p0, v0, p1, v1, best.duration);
        const double t = best.duration;
        const Eigen::Vector3d p_end = p0 + v0 * t + u.a0 * (t * t / 2) + u.jerk * (t * t * t / 6);
        const Eigen::Vector3d v_end = v0 + u.a0 * t + u.jerk * (t * t / 2);
        EXPECT_LT((p_end - p1).norm(), 1e-9 * (1 + p1.norm()));
        EXPECT_LT((v_end - v1).norm(), 1e-9 * (1 + v1.norm()));
        // integral |a0 + j s|^2 ds in closed form, plus rho T.
        const double energy = u.a0.squaredNorm() * t + u.a0.dot(u.jerk) * t * t +
                              u.jerk.squaredNorm() * t * t * t / 3.0;
        EXPECT_NEAR(energy + rho * t, best.cost, 1e-8 * (1 + best.cost));
    }
}

}  // namespace
}  // namespace kestrel::search
