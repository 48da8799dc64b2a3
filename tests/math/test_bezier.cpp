// Lets the tests assert that core/math never touches the heap.
#ifndef EIGEN_RUNTIME_NO_MALLOC
#define EIGEN_RUNTIME_NO_MALLOC
#endif
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <random>

#include "eigen_no_malloc.hpp"
#include "math/bezier.hpp"
#include "math/constants.hpp"

namespace kestrel::math {
namespace {

using kestrel::math::kNaN;
constexpr double kStartTime = 0.3;
constexpr double kDuration = 1.45;
// Times before, inside and after the span (up to 2.5 s past the end, s ~ 2.7).
constexpr double kTimes[] = {kStartTime - 1.0,
                             kStartTime,
                             kStartTime + 0.37,
                             kStartTime + 0.5 * kDuration,
                             kStartTime + kDuration,
                             kStartTime + kDuration + 1.1,
                             kStartTime + kDuration + 2.5};

BezierCurve3::ControlPoints random_control_points(int degree, unsigned seed) {
    std::mt19937 generator(seed);
    std::uniform_real_distribution<double> distribution(-2.0, 2.0);
    BezierCurve3::ControlPoints points(degree + 1, 3);
    for (int i = 0; i <= degree; ++i) {
        for (int d = 0; d < 3; ++d) {
            points(i, d) = distribution(generator);
        }
    }
    return points;
}

BezierCurve3 make_curve(int degree, unsigned seed) {
    BezierCurve3 curve;
    EXPECT_EQ(
        BezierCurve3::create(kStartTime, kDuration, random_control_points(degree, seed), &curve),
        MathStatus::kOk);
    return curve;
}

// Independent reference: de Casteljau at parameter s (valid as a polynomial identity for any
// s). If left_points is given it receives the control points of the curve restricted to [0, s].
Eigen::Vector3d de_casteljau(const BezierCurve3::ControlPoints& points, double s,
                             BezierCurve3::ControlPoints* left_points = nullptr) {
    BezierCurve3::ControlPoints work = points;
    const int n = static_cast<int>(points.rows()) - 1;
    if (left_points != nullptr) {
        *left_points = points;
        left_points->row(0) = work.row(0);
    }
    for (int r = 1; r <= n; ++r) {
        for (int i = 0; i <= n - r; ++i) {
            work.row(i) = (1.0 - s) * work.row(i) + s * work.row(i + 1);
        }
        if (left_points != nullptr) {
            left_points->row(r) = work.row(0);
        }
    }
    return work.row(0).transpose();
}

double scale_of(const Eigen::Vector3d& v) { return 1.0 + v.cwiseAbs().maxCoeff(); }

TEST(BezierCurve, DefaultIsZeroConstant) {
    const BezierCurve3 curve;
    EXPECT_EQ(curve.degree(), 0);
    EXPECT_EQ(curve.position(12.0), Eigen::Vector3d::Zero());
    EXPECT_EQ(curve.velocity(12.0), Eigen::Vector3d::Zero());
}

TEST(BezierCurve, EndpointInterpolationAndTangents) {
    test::EigenNoMallocScope no_malloc;
    for (int n = 1; n <= kMaxBezierDegree; ++n) {
        const BezierCurve3 curve = make_curve(n, 100u + static_cast<unsigned>(n));
        const auto& c = curve.control_points();
        EXPECT_EQ(curve.degree(), n);
        EXPECT_DOUBLE_EQ(curve.end_time(), kStartTime + kDuration);
        EXPECT_LT((curve.position(kStartTime) - c.row(0).transpose()).norm(), 1e-14);
        EXPECT_LT((curve.position(curve.end_time()) - c.row(n).transpose()).norm(), 1e-13);
        const Eigen::Vector3d start_tangent = (n / kDuration) * (c.row(1) - c.row(0)).transpose();
        const Eigen::Vector3d end_tangent = (n / kDuration) * (c.row(n) - c.row(n - 1)).transpose();
        EXPECT_LT((curve.velocity(kStartTime) - start_tangent).norm(), 1e-13);
        EXPECT_LT((curve.velocity(curve.end_time()) - end_tangent).norm(), 1e-12);
    }
}

TEST(BezierCurve, PositionMatchesDeCasteljauIncludingExtrapolation) {
    for (int n = 0; n <= kMaxBezierDegree; ++n) {
        const BezierCurve3 curve = make_curve(n, 200u + static_cast<unsigned>(n));
        for (double t : kTimes) {
            const Eigen::Vector3d expected =
                de_casteljau(curve.control_points(), curve.normalized_time(t));
            EXPECT_LT((curve.position(t) - expected).cwiseAbs().maxCoeff(),
                      1e-12 * scale_of(expected))
                << "n=" << n << " t=" << t;
        }
    }
}

TEST(BezierCurve, DerivativesMatchCentralDifferences) {
    constexpr double kStep = 1e-5;
    for (int n = 1; n <= kMaxBezierDegree; ++n) {
        const BezierCurve3 curve = make_curve(n, 300u + static_cast<unsigned>(n));
        for (double t : kTimes) {
            for (int k = 1; k <= 3; ++k) {
                const Eigen::Vector3d exact = curve.derivative(t, k);
                const Eigen::Vector3d difference =
                    (curve.derivative(t + kStep, k - 1) - curve.derivative(t - kStep, k - 1)) /
                    (2.0 * kStep);
                const double scale = scale_of(exact) + scale_of(curve.derivative(t, k - 1));
                EXPECT_LT((exact - difference).cwiseAbs().maxCoeff(), 1e-7 * scale)
                    << "n=" << n << " t=" << t << " k=" << k;
            }
        }
    }
}

TEST(BezierCurve, DerivativesMatchHodographCurves) {
    test::EigenNoMallocScope no_malloc;
    for (int n = 0; n <= kMaxBezierDegree; ++n) {
        const BezierCurve3 curve = make_curve(n, 400u + static_cast<unsigned>(n));
        const BezierCurve3 velocity_curve = curve.velocity_curve();
        const BezierCurve3 acceleration_curve = curve.acceleration_curve();
        EXPECT_EQ(velocity_curve.degree(), n >= 1 ? n - 1 : 0);
        EXPECT_EQ(acceleration_curve.degree(), n >= 2 ? n - 2 : 0);
        EXPECT_EQ(velocity_curve.start_time(), curve.start_time());
        EXPECT_EQ(velocity_curve.duration(), curve.duration());
        BezierCurve3 jerk_curve;
        ASSERT_EQ(curve.derivative_curve(3, &jerk_curve), MathStatus::kOk);
        for (double t : kTimes) {
            const Eigen::Vector3d v = curve.velocity(t);
            const Eigen::Vector3d a = curve.acceleration(t);
            const Eigen::Vector3d j = curve.derivative(t, 3);
            EXPECT_LT((v - velocity_curve.position(t)).cwiseAbs().maxCoeff(), 1e-12 * scale_of(v));
            EXPECT_LT((a - acceleration_curve.position(t)).cwiseAbs().maxCoeff(),
                      1e-12 * scale_of(a));
            EXPECT_LT((a - velocity_curve.velocity(t)).cwiseAbs().maxCoeff(), 1e-12 * scale_of(a));
            EXPECT_LT((j - jerk_curve.position(t)).cwiseAbs().maxCoeff(), 1e-12 * scale_of(j));
        }
    }
}

TEST(BezierCurve, HodographControlPointsHaveTimeScaling) {
    const int n = 5;
    const BezierCurve3 curve = make_curve(n, 7u);
    const auto& c = curve.control_points();
    const BezierCurve3 velocity_curve = curve.velocity_curve();
    const BezierCurve3 acceleration_curve = curve.acceleration_curve();
    const auto& v = velocity_curve.control_points();
    const auto& a = acceleration_curve.control_points();
    ASSERT_EQ(v.rows(), n);
    ASSERT_EQ(a.rows(), n - 1);
    for (int i = 0; i < n; ++i) {
        const Eigen::Vector3d expected = (n / kDuration) * (c.row(i + 1) - c.row(i)).transpose();
        EXPECT_LT((v.row(i).transpose() - expected).norm(), 1e-13);
    }
    for (int i = 0; i < n - 1; ++i) {
        const Eigen::Vector3d expected = (n * (n - 1) / (kDuration * kDuration)) *
                                         (c.row(i + 2) - 2.0 * c.row(i + 1) + c.row(i)).transpose();
        EXPECT_LT((a.row(i).transpose() - expected).norm(), 1e-12);
    }
}

TEST(BezierCurve, ExtrapolationMatchesCurveOnExtendedSpan) {
    // de Casteljau at s = 2.7 yields control points of the same polynomial on [t0, t0 + 2.7 T];
    // that curve must agree with the original everywhere, including past both spans.
    const double extension = 2.7;
    for (int n = 0; n <= kMaxBezierDegree; ++n) {
        const BezierCurve3 curve = make_curve(n, 500u + static_cast<unsigned>(n));
        BezierCurve3::ControlPoints extended_points;
        de_casteljau(curve.control_points(), extension, &extended_points);
        BezierCurve3 extended;
        ASSERT_EQ(
            BezierCurve3::create(kStartTime, extension * kDuration, extended_points, &extended),
            MathStatus::kOk);
        for (double t : kTimes) {
            for (int k = 0; k <= 2; ++k) {
                const Eigen::Vector3d expected = curve.derivative(t, k);
                EXPECT_LT((extended.derivative(t, k) - expected).cwiseAbs().maxCoeff(),
                          1e-11 * scale_of(expected) * std::pow(extension, n))
                    << "n=" << n << " t=" << t << " k=" << k;
            }
        }
    }
}

TEST(BezierCurve, OneDimensionalMatchesEachAxis) {
    const int n = 6;
    const BezierCurve3 curve = make_curve(n, 11u);
    for (int d = 0; d < 3; ++d) {
        BezierCurve1 axis;
        ASSERT_EQ(BezierCurve1::create(kStartTime, kDuration, curve.control_points().col(d), &axis),
                  MathStatus::kOk);
        for (double t : kTimes) {
            for (int k = 0; k <= 3; ++k) {
                // Same arithmetic per axis; bitwise equal under -ffp-contract=off, near otherwise.
                const double expected = curve.derivative(t, k)(d);
                EXPECT_NEAR(axis.derivative(t, k).value(), expected,
                            1e-13 * (1.0 + std::abs(expected)));
            }
        }
    }
}

TEST(BezierCurve, InvalidInputsRejectedAndOutputUntouched) {
    const BezierCurve3 original = make_curve(2, 13u);
    BezierCurve3 curve = original;
    const auto check_untouched = [&]() {
        EXPECT_EQ(curve.degree(), 2);
        EXPECT_EQ(curve.control_points(), original.control_points());
        EXPECT_EQ(curve.duration(), kDuration);
    };
    const Eigen::Matrix<double, 9, 3> too_many = Eigen::Matrix<double, 9, 3>::Ones();
    EXPECT_EQ(BezierCurve3::create(0.0, 1.0, too_many, &curve), MathStatus::kInvalidDegree);
    const Eigen::Matrix<double, 0, 3> none;
    EXPECT_EQ(BezierCurve3::create(0.0, 1.0, none, &curve), MathStatus::kInvalidDegree);
    const Eigen::MatrixXd wrong_columns = Eigen::MatrixXd::Ones(4, 2);
    EXPECT_EQ(BezierCurve3::create(0.0, 1.0, wrong_columns, &curve), MathStatus::kInvalidDimension);
    const Eigen::Matrix<double, 4, 3> good = Eigen::Matrix<double, 4, 3>::Ones();
    EXPECT_EQ(BezierCurve3::create(0.0, 0.0, good, &curve), MathStatus::kInvalidDuration);
    EXPECT_EQ(BezierCurve3::create(0.0, -1.0, good, &curve), MathStatus::kInvalidDuration);
    EXPECT_EQ(BezierCurve3::create(0.0, kNaN, good, &curve), MathStatus::kInvalidDuration);
    EXPECT_EQ(BezierCurve3::create(0.0, std::numeric_limits<double>::infinity(), good, &curve),
              MathStatus::kInvalidDuration);
    EXPECT_EQ(BezierCurve3::create(kNaN, 1.0, good, &curve), MathStatus::kNonFiniteInput);
    Eigen::Matrix<double, 4, 3> with_nan = good;
    with_nan(2, 1) = kNaN;
    EXPECT_EQ(BezierCurve3::create(0.0, 1.0, with_nan, &curve), MathStatus::kNonFiniteInput);
    EXPECT_EQ(BezierCurve3::create(0.0, 1.0, good, nullptr), MathStatus::kNullOutput);
    check_untouched();

    // Evaluation never crashes: NaN time or negative order give NaN.
    EXPECT_TRUE(original.position(kNaN).array().isNaN().all());
    EXPECT_TRUE(original.derivative(1.0, -1).array().isNaN().all());
    EXPECT_EQ(original.derivative(1.0, 3), Eigen::Vector3d::Zero());
    EXPECT_EQ(original.derivative_curve(-1, &curve), MathStatus::kInvalidDerivativeOrder);
    EXPECT_EQ(original.derivative_curve(1, nullptr), MathStatus::kNullOutput);
    check_untouched();
}

TEST(BezierCurve, CreateAcceptsFixedAndBoundedMatricesWithoutHeap) {
    test::EigenNoMallocScope no_malloc;
    const Eigen::Matrix<double, 8, 3> points = Eigen::Matrix<double, 8, 3>::Constant(0.5);
    BezierCurve3 curve;
    ASSERT_EQ(BezierCurve3::create(-2.0, 0.5, points, &curve), MathStatus::kOk);
    EXPECT_EQ(curve.degree(), kMaxBezierDegree);
    EXPECT_LT((curve.position(-1.0) - Eigen::Vector3d::Constant(0.5)).norm(), 1e-11);
    EXPECT_LT(curve.velocity(-1.0).norm(), 1e-9);
}

}  // namespace
}  // namespace kestrel::math
