#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>

#include "base/static_vector.hpp"
#include "math/polynomial_gram.hpp"
#include "predict/kalman_cv.hpp"
#include "predict/polynomial_regression.hpp"
#include "predict/prediction.hpp"
#include "predict_test_support.hpp"

namespace kestrel::predict {
namespace {

using test::sample_path;
using test::Window;
using test::window_of;

TEST(TargetPrediction, EvaluatesPolynomialAndItsDerivatives) {
    TargetPrediction p;
    EXPECT_FALSE(p.has_value());
    TargetPrediction::Coefficients c = TargetPrediction::Coefficients::Zero();
    c.row(0) << 1.0, 2.0, 3.0;
    c.row(1) << 0.5, 0.0, -1.0;
    c.row(3) << 0.0, 2.0, 0.0;  // y = 2 + 2 dt^3
    const Timestamp ref = Timestamp::from_seconds(5.0);
    p.set(ref, 3, c, ref - Duration::from_ms(1000), ref + Duration::from_ms(2000),
          PredictionQuality::kGood);
    const Timestamp t = ref + Duration::from_ms(1500);
    EXPECT_TRUE(p.covers(t));
    EXPECT_FALSE(p.covers(ref + Duration::from_ms(2001)));
    EXPECT_NEAR(p.position(t).x(), 1.75, 1e-12);
    EXPECT_NEAR(p.position(t).y(), 2.0 + 2.0 * 3.375, 1e-12);
    EXPECT_NEAR(p.velocity(t).y(), 6.0 * 2.25, 1e-12);
    EXPECT_NEAR(p.acceleration(t).y(), 12.0 * 1.5, 1e-12);
    EXPECT_NEAR(p.velocity(t).z(), -1.0, 1e-12);
    p.mark_stale();
    EXPECT_EQ(p.quality(), PredictionQuality::kStale);
    p.clear();
    p.mark_stale();
    EXPECT_EQ(p.quality(), PredictionQuality::kNone);
}

// Chen et al.: the stacked least-squares solve must equal the normal-equation solution
// (A'A + lambda m G) a = A'p, assembled here directly.
TEST(PolynomialRegression, MatchesNormalEquations) {
    const auto path = [](double t) -> Eigen::Vector3d {
        return {std::sin(t), std::cos(0.7 * t), 0.1 * t};
    };
    const std::vector<TargetObservation> obs = sample_path(path, 30);
    const Window w = window_of(obs);
    PredictorConfig config;
    PolynomialRegression method;
    TargetPrediction prediction;
    ASSERT_EQ(method.fit(w, config, prediction).outcome, FitOutcome::kOptimal);

    const double tL = obs.back().stamp.seconds();
    Eigen::Matrix<double, 6, 6> normal = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 3> rhs = Eigen::Matrix<double, 6, 3>::Zero();
    for (const auto& o : obs) {
        Eigen::Matrix<double, 1, 6> row;
        const double dt = o.stamp.seconds() - tL;
        for (int j = 0; j < 6; ++j) row(j) = std::pow(dt, j);
        normal += row.transpose() * row;
        rhs += row.transpose() * (o.position - obs.back().position).transpose();
    }
    math::BoundedMatrix gram;
    ASSERT_EQ(math::monomial_gram_matrix(5, 0.0, obs.front().stamp.seconds() - tL, 2.5, 2, &gram),
              math::MathStatus::kOk);
    normal += config.regularizer_weight * 30.0 * gram;
    const Eigen::Matrix<double, 6, 3> a = normal.ldlt().solve(rhs);
    for (int j = 0; j < 6; ++j) {
        const Eigen::Vector3d expected =
            a.row(j).transpose() + (j == 0 ? obs.back().position : Eigen::Vector3d::Zero());
        EXPECT_LT((prediction.coefficients().row(j).transpose() - expected).norm(), 1e-8) << j;
    }
}

TEST(PolynomialRegression, ReproducesConstantVelocity) {
    const Eigen::Vector3d v(2.0, -1.0, 0.5);
    const auto path = [&](double t) -> Eigen::Vector3d { return v * t; };
    const Window w = window_of(sample_path(path, 30));
    PolynomialRegression method;
    TargetPrediction prediction;
    ASSERT_EQ(method.fit(w, PredictorConfig(), prediction).outcome, FitOutcome::kOptimal);
    const Timestamp future = w.back().stamp + Duration::from_seconds(2.5);
    EXPECT_LT((prediction.position(future) - path(future.seconds())).norm(), 1e-9);
}

// The filter converges on a noise-free straight line and extrapolates along it.
TEST(ConstantVelocityKalman, ConvergesOnConstantVelocity) {
    const Eigen::Vector3d v(1.5, 0.5, 0.0);
    const auto path = [&](double t) -> Eigen::Vector3d { return v * t; };
    const std::vector<TargetObservation> obs = sample_path(path, 200);
    ConstantVelocityKalman method;
    TargetPrediction prediction;
    Window w;
    for (const auto& o : obs) {
        if (w.full()) w.erase(0);
        ASSERT_TRUE(w.push_back(o));
        if (w.size() >= kMinObservations) {
            ASSERT_EQ(method.fit(w, PredictorConfig(), prediction).outcome, FitOutcome::kOptimal);
        }
    }
    EXPECT_LT((prediction.velocity(obs.back().stamp) - v).norm(), 1e-3);
    const Timestamp future = obs.back().stamp + Duration::from_seconds(2.0);
    EXPECT_LT((prediction.position(future) - path(future.seconds())).norm(), 1e-2);
}

TEST(ConstantVelocityKalman, RestartsWhenTheWindowNoLongerHoldsItsState) {
    const auto path = [](double t) -> Eigen::Vector3d { return {t, 0.0, 0.0}; };
    ConstantVelocityKalman method;
    TargetPrediction prediction;
    Window w = window_of(sample_path(path, 10, 0.0));
    ASSERT_EQ(method.fit(w, PredictorConfig(), prediction).outcome, FitOutcome::kOptimal);
    // A new window far away in time and space: the filter must start from it, not blend.
    Window later = window_of(sample_path(
        [](double t) -> Eigen::Vector3d {
            return {100.0, t, 0.0};
        },
        5, 50.0));
    ASSERT_EQ(method.fit(later, PredictorConfig(), prediction).outcome, FitOutcome::kOptimal);
    EXPECT_NEAR(prediction.position(later.back().stamp).x(), 100.0, 1e-6);
}

}  // namespace
}  // namespace kestrel::predict
