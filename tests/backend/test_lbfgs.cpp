#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>

#include "alloc_guard.hpp"
#include "base/rng.hpp"
#include "optim/lbfgs.hpp"

namespace kestrel::optim {
namespace {

using Workspace = LbfgsWorkspace<64, 16>;
using Vector = Workspace::Vector;

// Extended Rosenbrock: sum over pairs of 100 (x2 - x1^2)^2 + (1 - x1)^2; minimum 0 at all ones.
struct Rosenbrock {
    int calls = 0;
    double operator()(const Vector& x, Vector& g) {
        ++calls;
        g.setZero(x.size());
        double f = 0.0;
        for (Eigen::Index i = 0; i + 1 < x.size(); i += 2) {
            const double a = x(i + 1) - x(i) * x(i);
            const double b = 1.0 - x(i);
            f += 100.0 * a * a + b * b;
            g(i) = -400.0 * a * x(i) - 2.0 * b;
            g(i + 1) = 200.0 * a;
        }
        return f;
    }
};

// 0.5 (x - c)' D (x - c) with D diagonal, condition number 1e3.
struct Quadratic {
    Vector center;
    Vector diagonal;
    explicit Quadratic(Eigen::Index n) : center(n), diagonal(n) {
        for (Eigen::Index i = 0; i < n; ++i) {
            center(i) = std::sin(static_cast<double>(i));
            diagonal(i) = std::pow(1.0e3, static_cast<double>(i) / static_cast<double>(n - 1));
        }
    }
    double operator()(const Vector& x, Vector& g) {
        g = diagonal.cwiseProduct(x - center);
        return 0.5 * (x - center).dot(g);
    }
};

// A barrier: -sum ln(1 - x_i^2) + sum (x_i - 0.9)^2 * 10; NaN outside (-1, 1), as log gives.
struct Barrier {
    double operator()(const Vector& x, Vector& g) {
        g.resize(x.size());
        double f = 0.0;
        for (Eigen::Index i = 0; i < x.size(); ++i) {
            const double r = 1.0 - x(i) * x(i);
            f += -std::log(r) + 10.0 * (x(i) - 0.9) * (x(i) - 0.9);
            g(i) = 2.0 * x(i) / r + 20.0 * (x(i) - 0.9);
        }
        return f;
    }
};

TEST(Lbfgs, RosenbrockReachesMinimumWithinBudget) {
    auto ws = std::make_unique<Workspace>();
    for (const Eigen::Index n : {2, 10, 40}) {
        Rosenbrock f;
        Vector x(n);
        for (Eigen::Index i = 0; i < n; i += 2) {
            x(i) = -1.2;
            x(i + 1) = 1.0;
        }
        LbfgsConfig config;
        config.max_iterations = 200;
        config.max_evaluations = 600;
        config.gradient_tolerance = 1e-8;
        const LbfgsResult r = lbfgs_minimize(f, x, config, *ws);
        EXPECT_EQ(r.status, LbfgsStatus::kConverged) << n << " " << to_string(r.status);
        EXPECT_LT(r.cost, 1e-12) << n;
        EXPECT_LT((x - Vector::Ones(n)).lpNorm<Eigen::Infinity>(), 1e-5) << n;
        EXPECT_LE(r.evaluations, config.max_evaluations);
        EXPECT_EQ(r.evaluations, f.calls);
    }
}

TEST(Lbfgs, ConvexQuadraticConvergesFast) {
    auto ws = std::make_unique<Workspace>();
    const Eigen::Index n = 50;
    Quadratic f(n);
    Vector x = Vector::Zero(n);
    LbfgsConfig config;
    config.gradient_tolerance = 1e-9;
    config.max_iterations = 400;
    config.max_evaluations = 800;
    const LbfgsResult r = lbfgs_minimize(f, x, config, *ws);
    EXPECT_EQ(r.status, LbfgsStatus::kConverged);
    EXPECT_LT((x - f.center).lpNorm<Eigen::Infinity>(), 1e-8);
    EXPECT_LT(r.iterations, 400);
}

TEST(Lbfgs, BudgetIsANormalOutcomeReturningTheBestPoint) {
    auto ws = std::make_unique<Workspace>();
    for (const int budget : {1, 3, 7, 20}) {
        Rosenbrock f;
        Vector x(2);
        x << -1.2, 1.0;
        Vector g(2);
        const double f0 = f(x, g);
        LbfgsConfig config;
        config.max_evaluations = budget;
        config.max_iterations = 1000;
        const LbfgsResult r = lbfgs_minimize(f, x, config, *ws);
        EXPECT_EQ(r.status, LbfgsStatus::kBudgetExhausted) << budget;
        EXPECT_LE(r.evaluations, budget);
        EXPECT_LE(r.cost, f0);
        EXPECT_DOUBLE_EQ(f(x, g), r.cost);  // x is the best point seen
    }
    Rosenbrock f;
    Vector x(2);
    x << -1.2, 1.0;
    LbfgsConfig config;
    config.max_iterations = 5;
    const LbfgsResult r = lbfgs_minimize(f, x, config, *ws);
    EXPECT_EQ(r.status, LbfgsStatus::kBudgetExhausted);
    EXPECT_EQ(r.iterations, 5);
}

TEST(Lbfgs, NonFiniteTrialsShrinkTheStep) {
    auto ws = std::make_unique<Workspace>();
    Barrier f;
    Vector x = Vector::Constant(1, 0.5);  // the first (unit) trial lands at 1.5, outside
    LbfgsConfig config;
    config.max_step = 10.0;
    config.gradient_tolerance = 1e-9;
    const LbfgsResult r = lbfgs_minimize(f, x, config, *ws);
    EXPECT_EQ(r.status, LbfgsStatus::kConverged) << to_string(r.status);
    EXPECT_TRUE(x.allFinite());
    EXPECT_LT(x.maxCoeff(), 1.0);
    EXPECT_GT(r.non_finite_trials, 0);
    // Stationary point of -ln(1 - x^2) + 10 (x - 0.9)^2: 2x / (1 - x^2) + 20 (x - 0.9) = 0.
    const double xs = x(0);
    EXPECT_NEAR(2 * xs / (1 - xs * xs) + 20 * (xs - 0.9), 0.0, 1e-6);
}

TEST(Lbfgs, RejectsBadStartsAndSettings) {
    auto ws = std::make_unique<Workspace>();
    Rosenbrock f;
    Vector x(2);
    x << std::numeric_limits<double>::quiet_NaN(), 1.0;
    EXPECT_EQ(lbfgs_minimize(f, x, LbfgsConfig(), *ws).status, LbfgsStatus::kNotFiniteStart);
    Barrier b;
    x << 2.0, 0.0;  // outside the barrier's domain
    EXPECT_EQ(lbfgs_minimize(b, x, LbfgsConfig(), *ws).status, LbfgsStatus::kNotFiniteStart);
    x << 0.0, 0.0;
    LbfgsConfig bad;
    bad.wolfe = 1e-5;  // below armijo
    EXPECT_EQ(lbfgs_minimize(f, x, bad, *ws).status, LbfgsStatus::kInvalidArgument);
    Vector empty(0);
    EXPECT_EQ(lbfgs_minimize(f, empty, LbfgsConfig(), *ws).status, LbfgsStatus::kInvalidArgument);
}

TEST(Lbfgs, WrongGradientEndsInLineSearchFailureAfterReset) {
    auto ws = std::make_unique<Workspace>();
    // The gradient points uphill: no step along -g decreases the cost.
    auto f = [](const Vector& x, Vector& g) {
        g = -2.0 * x;
        return x.squaredNorm();
    };
    Vector x = Vector::Constant(3, 1.0);
    const LbfgsResult r = lbfgs_minimize(f, x, LbfgsConfig(), *ws);
    EXPECT_EQ(r.status, LbfgsStatus::kLineSearchFailed);
    EXPECT_GE(r.line_search_failures, 1);
    EXPECT_DOUBLE_EQ(r.cost, 3.0);  // the start was the best point seen
    EXPECT_EQ(x, Vector::Constant(3, 1.0));
}

TEST(Lbfgs, ShortHistoryStillConverges) {
    auto ws = std::make_unique<LbfgsWorkspace<64, 2>>();
    Rosenbrock f;
    LbfgsWorkspace<64, 2>::Vector x(10);
    for (Eigen::Index i = 0; i < 10; i += 2) x.segment<2>(i) << -1.2, 1.0;
    LbfgsConfig config;
    config.max_iterations = 500;
    config.max_evaluations = 2000;
    config.gradient_tolerance = 1e-8;
    const LbfgsResult r = lbfgs_minimize(f, x, config, *ws);
    EXPECT_EQ(r.status, LbfgsStatus::kConverged);
    EXPECT_LT(r.cost, 1e-12);
}

TEST(Lbfgs, DeterministicAndHeapFree) {
    auto ws = std::make_unique<Workspace>();
    Rng rng(7);
    Vector first(10);
    Vector again(10);
    {
        test::NoHeapScope guard("lbfgs solves");
        for (int k = 0; k < 2000; ++k) {
            Rosenbrock f;
            Vector x(10);
            for (Eigen::Index i = 0; i < 10; ++i) x(i) = rng.uniform(-2.0, 2.0);
            Vector copy = x;
            LbfgsConfig config;
            config.max_evaluations = 80;
            (void)lbfgs_minimize(f, x, config, *ws);
            (void)lbfgs_minimize(f, copy, config, *ws);
            ASSERT_EQ(x, copy);
            if (k == 0) first = x;
        }
    }
    Rng rng2(7);
    Rosenbrock f;
    for (Eigen::Index i = 0; i < 10; ++i) again(i) = rng2.uniform(-2.0, 2.0);
    LbfgsConfig config;
    config.max_evaluations = 80;
    (void)lbfgs_minimize(f, again, config, *ws);
    EXPECT_EQ(first, again);
}

}  // namespace
}  // namespace kestrel::optim
