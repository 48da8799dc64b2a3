#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>

#include "base/static_vector.hpp"
#include "math/bernstein.hpp"
#include "predict/bezier_regression.hpp"
#include "predict_test_support.hpp"

namespace kestrel::predict {
namespace {

using test::at;
using test::sample_path;
using test::Window;
using test::window_of;

PredictorConfig paper_config() {
    PredictorConfig c;  // n = 5, L = 30, k_t = 1.2, w_p = 15, horizon 2.5 s, bounds 5 / 5
    return c;
}

// A straight line at constant speed costs nothing in the regularizer and breaks no bound, so the
// fit must reproduce it, extrapolation included, to the accuracy the problem's conditioning
// allows (the regularizer outweighs the residual by about 1e4).
TEST(BezierRegression, ReproducesConstantVelocityExactly) {
    const Eigen::Vector3d p0(3.0, -2.0, 1.0), v(1.2, -0.7, 0.1);
    const auto path = [&](double t) -> Eigen::Vector3d { return p0 + v * (t - 10.0); };
    const Window w = window_of(sample_path(path, 30));
    BezierRegression method;
    TargetPrediction prediction;
    const FitReport report = method.fit(w, paper_config(), prediction);
    ASSERT_EQ(report.outcome, FitOutcome::kOptimal);
    EXPECT_EQ(prediction.quality(), PredictionQuality::kGood);
    EXPECT_EQ(prediction.reference(), w.back().stamp);
    EXPECT_EQ(prediction.valid_from(), w.front().stamp);
    EXPECT_EQ(prediction.valid_until(), w.back().stamp + Duration::from_seconds(2.5));
    for (double dt = -1.45; dt <= 2.5; dt += 0.1) {
        const Timestamp t = w.back().stamp + Duration::from_seconds(dt);
        EXPECT_LT((prediction.position(t) - path(t.seconds())).norm(), 1e-7) << dt;
        EXPECT_LT((prediction.velocity(t) - v).norm(), 1e-7) << dt;
        EXPECT_LT(prediction.acceleration(t).norm(), 1e-6) << dt;
    }
}

// Independent check of the cost: assemble the normal equations with the Hessian's regularizer
// integrated numerically (composite Simpson on the basis' second derivatives) and solve with
// a plain Cholesky; with no bound active the QP answer must agree.
TEST(BezierRegression, MatchesIndependentlyAssembledUnconstrainedSolution) {
    const auto path = [](double t) -> Eigen::Vector3d {
        return {std::sin(0.8 * t), 0.3 * std::cos(1.3 * t), 0.05 * t};
    };
    const std::vector<TargetObservation> obs = sample_path(path, 30);
    const Window w = window_of(obs);
    const PredictorConfig config = paper_config();
    BezierRegression method;
    TargetPrediction prediction;
    ASSERT_EQ(method.fit(w, config, prediction).outcome, FitOutcome::kOptimal);
    for (int axis = 0; axis < 3; ++axis) {
        EXPECT_EQ(method.axis_result(axis).active_set.count, 0) << "bounds should be inactive";
    }

    const int n = config.degree;
    const double tL = obs.back().stamp.seconds();
    const double t1 = obs.front().stamp.seconds();
    const double span = tL - t1;
    const int m = static_cast<int>(obs.size());
    Eigen::Matrix<double, 6, 6> h = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 3> rhs = Eigen::Matrix<double, 6, 3>::Zero();
    math::BasisRow b;
    for (int i = 0; i < m; ++i) {
        const double age = tL - obs[static_cast<std::size_t>(i)].stamp.seconds();
        const double weight = i == m - 1 ? 1.0 : std::tanh(config.time_weight / age);
        ASSERT_EQ(math::bernstein_basis(
                      n, (obs[static_cast<std::size_t>(i)].stamp.seconds() - t1) / span, 0, &b),
                  math::MathStatus::kOk);
        h += weight * b.transpose() * b;
        rhs += weight * b.transpose() *
               (obs[static_cast<std::size_t>(i)].position - obs.back().position).transpose();
    }
    const int intervals = 4000;
    const double a = 0.0, z = (tL + config.horizon_s - t1) / span;  // in s units
    const double hs = (z - a) / intervals;
    Eigen::Matrix<double, 6, 6> reg = Eigen::Matrix<double, 6, 6>::Zero();
    for (int k = 0; k <= intervals; ++k) {
        const double s = a + hs * k;
        const double simpson = (k == 0 || k == intervals) ? 1.0 : (k % 2 == 1 ? 4.0 : 2.0);
        ASSERT_EQ(math::bernstein_basis(n, s, 2, &b), math::MathStatus::kOk);
        // d2/dt2 = d2/ds2 / T^2, dt = T ds.
        reg += simpson * (hs / 3.0) * span * (b.transpose() * b) / std::pow(span, 4);
    }
    h += config.regularizer_weight * m * reg;
    const Eigen::Matrix<double, 6, 3> control = h.llt().solve(rhs);
    for (int k = 0; k <= 20; ++k) {
        const double s = 1.0 + 1.7 * k / 20.0;  // from t_L to t_p
        ASSERT_EQ(math::bernstein_basis(n, s, 0, &b), math::MathStatus::kOk);
        const Eigen::Vector3d expected = (b * control).transpose() + obs.back().position;
        const Timestamp t = Timestamp::from_seconds(t1 + s * span);
        EXPECT_LT((prediction.position(t) - expected).norm(), 1e-7) << s;
    }
}

// A target faster than the bound: the fit must respect v_mp and a_mp everywhere on
// [t_1, t_p] (the hodograph bounds hold on the whole curve, not just at samples).
TEST(BezierRegression, RespectsVelocityAndAccelerationBounds) {
    const auto path = [](double t) -> Eigen::Vector3d {
        return {9.0 * t, 3.0 * std::sin(4.0 * t), 0.0};
    };
    const Window w = window_of(sample_path(path, 30));
    PredictorConfig config = paper_config();
    config.max_speed = 5.0;
    config.max_accel = 4.0;
    BezierRegression method;
    TargetPrediction prediction;
    const FitReport report = method.fit(w, config, prediction);
    ASSERT_EQ(report.outcome, FitOutcome::kOptimal);
    EXPECT_GT(report.solver_iterations, 0);
    for (double dt = -1.45; dt <= 2.5; dt += 0.01) {
        const Timestamp t = w.back().stamp + Duration::from_seconds(dt);
        const Eigen::Vector3d v = prediction.velocity(t);
        const Eigen::Vector3d acc = prediction.acceleration(t);
        for (int axis = 0; axis < 3; ++axis) {
            EXPECT_LE(std::fabs(v(axis)), 5.0 + 1e-9) << dt;
            EXPECT_LE(std::fabs(acc(axis)), 4.0 + 1e-9) << dt;
        }
    }
    for (int axis = 0; axis < 3; ++axis) {
        EXPECT_LT(method.axis_result(axis).kkt.max_relative(), 1e-9) << axis;
    }
}

TEST(BezierRegression, PinnedCurvePassesThroughNewestObservation) {
    const auto path = [](double t) -> Eigen::Vector3d { return {std::cos(t), t * 0.5, 1.0}; };
    std::vector<TargetObservation> obs = sample_path(path, 30);
    obs.back().position += Eigen::Vector3d(0.4, -0.3, 0.2);  // a noisy newest sample
    const Window w = window_of(obs);
    PredictorConfig config = paper_config();
    config.pin_latest = true;
    BezierRegression method("bezier_pinned");
    TargetPrediction prediction;
    ASSERT_EQ(method.fit(w, config, prediction).outcome, FitOutcome::kOptimal);
    EXPECT_LT((prediction.position(obs.back().stamp) - obs.back().position).norm(), 1e-9);

    config.pin_latest = false;
    BezierRegression free_method;
    ASSERT_EQ(free_method.fit(w, config, prediction).outcome, FitOutcome::kOptimal);
    EXPECT_GT((prediction.position(obs.back().stamp) - obs.back().position).norm(), 1e-3);
}

// A target far faster and more curved than the bounds allow makes nearly every bound want to be
// active. With a budget of one iteration per axis the fit must stop there, report itself
// degraded, and still hand back a curve inside the bounds over the whole window.
TEST(BezierRegression, IterationCapHoldsAndYieldsAFeasibleCurve) {
    const auto path = [](double t) -> Eigen::Vector3d {
        const double u = t - 10.0;
        return {30.0 * u + 40.0 * u * u, -30.0 * u - 40.0 * u * u, 20.0 * std::sin(8.0 * u)};
    };
    const Window w = window_of(sample_path(path, 30));
    PredictorConfig config = paper_config();
    BezierRegression unlimited;
    TargetPrediction prediction;
    const FitReport full = unlimited.fit(w, config, prediction);
    ASSERT_EQ(full.outcome, FitOutcome::kOptimal);
    EXPECT_LE(full.solver_iterations, 3 * config.qp_max_iterations);
    EXPECT_GT(full.solver_iterations, 3) << "the problem must need more than the small budget";

    config.qp_max_iterations = 1;
    BezierRegression capped;
    const FitReport report = capped.fit(w, config, prediction);
    ASSERT_EQ(report.outcome, FitOutcome::kDegraded);
    EXPECT_LE(report.solver_iterations, 3);
    EXPECT_EQ(prediction.quality(), PredictionQuality::kDegraded);
    for (double dt = -1.45; dt <= 2.5; dt += 0.01) {
        const Timestamp t = w.back().stamp + Duration::from_seconds(dt);
        EXPECT_LE(prediction.velocity(t).cwiseAbs().maxCoeff(), config.max_speed + 1e-7) << dt;
        EXPECT_LE(prediction.acceleration(t).cwiseAbs().maxCoeff(), config.max_accel + 1e-7) << dt;
    }
}

TEST(BezierRegression, DegreesTwoToSevenAllFit) {
    const auto path = [](double t) -> Eigen::Vector3d { return {t, 0.2 * t * t, -t}; };
    const Window w = window_of(sample_path(path, 30));
    for (int n = 2; n <= 7; ++n) {
        PredictorConfig config = paper_config();
        config.degree = n;
        BezierRegression method;
        TargetPrediction prediction;
        EXPECT_EQ(method.fit(w, config, prediction).outcome, FitOutcome::kOptimal) << n;
        EXPECT_EQ(prediction.degree(), n);
        // The regularizer flattens the 0.4 m/s^2 curvature: a few centimetres of lag at t_L.
        EXPECT_LT((prediction.position(w.back().stamp) - w.back().position).norm(), 0.1) << n;
    }
}

}  // namespace
}  // namespace kestrel::predict
