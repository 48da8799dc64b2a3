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
#include "math/polynomial_gram.hpp"

namespace kestrel::math {
namespace {

using kestrel::math::kNaN;
constexpr double kGramStart = 0.3;
constexpr double kGramDuration = 1.45;
// Entry-wise tolerance relative to the largest entry of the reference matrix.
constexpr double kRelativeTolerance = 1e-10;

// 20-point Gauss-Legendre rule on [-1, 1] (exact for polynomials of degree <= 39; the
// integrands here have degree <= 14). Nodes by Newton iteration on P_20.
struct GaussLegendre20 {
    static constexpr int kPoints = 20;
    double nodes[kPoints];
    double weights[kPoints];

    GaussLegendre20() {
        const double pi = std::acos(-1.0);
        for (int i = 0; i < kPoints; ++i) {
            double x = std::cos(pi * (i + 0.75) / (kPoints + 0.5));
            double derivative = 0.0;
            for (int iteration = 0; iteration < 100; ++iteration) {
                double p_previous = 1.0;
                double p_current = x;
                for (int m = 2; m <= kPoints; ++m) {
                    const double p_next =
                        ((2.0 * m - 1.0) * x * p_current - (m - 1.0) * p_previous) / m;
                    p_previous = p_current;
                    p_current = p_next;
                }
                derivative = kPoints * (x * p_current - p_previous) / (x * x - 1.0);
                const double step = p_current / derivative;
                x -= step;
                if (std::abs(step) < 1e-16) {
                    break;
                }
            }
            nodes[i] = x;
            weights[i] = 2.0 / ((1.0 - x * x) * derivative * derivative);
        }
    }

    // integral_a^b row(t)^T row(t) dt for a row-valued function.
    template <typename RowFunction>
    BoundedMatrix outer_product_integral(double a, double b, int size, RowFunction row_at) const {
        BoundedMatrix result = BoundedMatrix::Zero(size, size);
        const double half = 0.5 * (b - a);
        const double mid = 0.5 * (a + b);
        for (int i = 0; i < kPoints; ++i) {
            const BasisRow row = row_at(mid + half * nodes[i]);
            result += (weights[i] * half) * (row.transpose() * row);
        }
        return result;
    }

    template <typename Function>
    double integral(double a, double b, Function f) const {
        double sum = 0.0;
        for (int i = 0; i < kPoints; ++i) {
            sum += weights[i] * f(0.5 * (a + b) + 0.5 * (b - a) * nodes[i]);
        }
        return 0.5 * (b - a) * sum;
    }
};

const GaussLegendre20& quadrature() {
    static const GaussLegendre20 rule;
    return rule;
}

struct Interval {
    double begin;
    double end;
    const char* name;
};

// Span, sub-interval, past the span (the predictor's extrapolation case), straddling both ends,
// and entirely after / before the span.
const Interval kBezierIntervals[] = {
    {kGramStart, kGramStart + kGramDuration, "span"},
    {kGramStart + 0.2 * kGramDuration, kGramStart + 0.7 * kGramDuration, "sub"},
    {kGramStart, kGramStart + kGramDuration + 2.5, "past"},
    {kGramStart - 0.8, kGramStart + kGramDuration + 1.0, "straddle"},
    {kGramStart + kGramDuration + 0.5, kGramStart + kGramDuration + 2.5, "after"},
    {kGramStart - 1.2, kGramStart - 0.1, "before"},
};

// Baseline uses times relative to the newest observation: ranges <= 0, mixed and positive.
const Interval kMonomialIntervals[] = {
    {-2.0, 0.0, "history"}, {-1.5, 0.7, "mixed"},  {0.3, 2.0, "future"},
    {-3.2, -2.9, "far"},    {0.0, 2.5, "horizon"},
};

double max_abs(const BoundedMatrix& m) { return m.cwiseAbs().maxCoeff(); }

void expect_matrix_near(const BoundedMatrix& actual, const BoundedMatrix& reference,
                        const char* context, int n, int k) {
    ASSERT_EQ(actual.rows(), reference.rows());
    ASSERT_EQ(actual.cols(), reference.cols());
    const double scale = max_abs(reference);
    if (scale == 0.0) {
        EXPECT_EQ(max_abs(actual), 0.0) << context << " n=" << n << " k=" << k;
        return;
    }
    EXPECT_LE(max_abs(actual - reference), kRelativeTolerance * scale)
        << context << " n=" << n << " k=" << k;
}

void expect_symmetric_positive_semidefinite(const BoundedMatrix& gram) {
    EXPECT_EQ(max_abs(gram - gram.transpose()), 0.0);
    const double scale = max_abs(gram);
    if (scale == 0.0) {
        return;
    }
    const Eigen::SelfAdjointEigenSolver<BoundedMatrix> solver(gram);
    EXPECT_GE(solver.eigenvalues().minCoeff(), -1e-12 * scale * static_cast<double>(gram.rows()));
}

TEST(Quadrature, ReferenceRuleIsExact) {
    for (int m = 0; m <= 20; ++m) {
        const double exact = (std::pow(2.0, m + 1) - std::pow(-0.5, m + 1)) / (m + 1);
        EXPECT_NEAR(quadrature().integral(-0.5, 2.0, [m](double t) { return std::pow(t, m); }),
                    exact, 1e-13 * std::abs(exact));
    }
}

TEST(BezierGram, MatchesQuadratureOnAllIntervals) {
    for (int n = 1; n <= kMaxBezierDegree; ++n) {
        for (const Interval& interval : kBezierIntervals) {
            for (int k = 0; k <= 3; ++k) {
                BoundedMatrix gram;
                {
                    test::EigenNoMallocScope no_malloc;
                    ASSERT_EQ(bezier_gram_matrix(n, kGramStart, kGramDuration, interval.begin,
                                                 interval.end, k, &gram),
                              MathStatus::kOk);
                }
                const BoundedMatrix reference = quadrature().outer_product_integral(
                    interval.begin, interval.end, n + 1, [n, k](double t) {
                        BasisRow row;
                        EXPECT_EQ(bezier_basis_row(n, kGramStart, kGramDuration, t, k, &row),
                                  MathStatus::kOk);
                        return row;
                    });
                expect_matrix_near(gram, reference, interval.name, n, k);
                expect_symmetric_positive_semidefinite(gram);
            }
        }
    }
}

TEST(BezierGram, QuadraticFormIsIntegralOfSquaredDerivative) {
    std::mt19937 generator(17u);
    std::uniform_real_distribution<double> distribution(-3.0, 3.0);
    for (int n = 1; n <= kMaxBezierDegree; ++n) {
        CoefficientVector control(n + 1);
        for (int i = 0; i <= n; ++i) {
            control(i) = distribution(generator);
        }
        BezierCurve1 curve;
        ASSERT_EQ(BezierCurve1::create(kGramStart, kGramDuration, control, &curve),
                  MathStatus::kOk);
        for (const Interval& interval : kBezierIntervals) {
            for (int k = 0; k <= 3; ++k) {
                BoundedMatrix gram;
                ASSERT_EQ(bezier_gram_matrix(n, kGramStart, kGramDuration, interval.begin,
                                             interval.end, k, &gram),
                          MathStatus::kOk);
                const double form = control.dot(gram * control);
                const double integral =
                    quadrature().integral(interval.begin, interval.end, [&curve, k](double t) {
                        const double value = curve.derivative(t, k).value();
                        return value * value;
                    });
                // Tolerance relative to |c|^2 |Q|: the scale of the terms being summed.
                EXPECT_NEAR(form, integral,
                            kRelativeTolerance * (control.squaredNorm() * max_abs(gram) + 1e-300))
                    << interval.name << " n=" << n << " k=" << k;
                EXPECT_GE(form, -1e-12 * control.squaredNorm() * max_abs(gram));
            }
        }
    }
}

TEST(BezierGram, MatchesClosedFormsOnSpan) {
    // integral_0^1 b_n^i b_n^j ds = C(n,i) C(n,j) / ((2n+1) C(2n, i+j)).
    for (int n = 0; n <= kMaxBezierDegree; ++n) {
        BoundedMatrix gram;
        ASSERT_EQ(bezier_gram_matrix(n, kGramStart, kGramDuration, kGramStart,
                                     kGramStart + kGramDuration, 0, &gram),
                  MathStatus::kOk);
        BoundedMatrix expected(n + 1, n + 1);
        for (int i = 0; i <= n; ++i) {
            for (int j = 0; j <= n; ++j) {
                expected(i, j) = kGramDuration * binomial_coefficient(n, i) *
                                 binomial_coefficient(n, j) /
                                 ((2.0 * n + 1.0) * binomial_coefficient(2 * n, i + j));
            }
        }
        expect_matrix_near(gram, expected, "closed form Q0", n, 0);
    }
    // Linear curve: velocity (c1 - c0)/T is constant, so Q1 = (b - a)/T^2 [[1, -1], [-1, 1]]
    // on any interval, including one well past the span.
    BoundedMatrix gram;
    ASSERT_EQ(bezier_gram_matrix(1, kGramStart, kGramDuration, 5.0, 8.5, 1, &gram),
              MathStatus::kOk);
    const double value = 3.5 / (kGramDuration * kGramDuration);
    EXPECT_NEAR(gram(0, 0), value, 1e-14 * value);
    EXPECT_NEAR(gram(0, 1), -value, 1e-14 * value);
    EXPECT_NEAR(gram(1, 1), value, 1e-14 * value);
}

TEST(BezierGram, AdditiveOverAdjacentIntervals) {
    const double a = kGramStart - 0.4;
    const double b = kGramStart + 0.6 * kGramDuration;
    const double c = kGramStart + kGramDuration + 2.5;
    for (int n = 1; n <= kMaxBezierDegree; ++n) {
        for (int k = 0; k <= 3; ++k) {
            BoundedMatrix whole;
            BoundedMatrix left;
            BoundedMatrix right;
            ASSERT_EQ(bezier_gram_matrix(n, kGramStart, kGramDuration, a, c, k, &whole),
                      MathStatus::kOk);
            ASSERT_EQ(bezier_gram_matrix(n, kGramStart, kGramDuration, a, b, k, &left),
                      MathStatus::kOk);
            ASSERT_EQ(bezier_gram_matrix(n, kGramStart, kGramDuration, b, c, k, &right),
                      MathStatus::kOk);
            expect_matrix_near(left + right, whole, "additivity", n, k);
        }
    }
}

TEST(BezierGram, LowDegreePolynomialsAreInNullSpace) {
    // Control points of a constant curve (all equal) are annihilated by Q_k, k >= 1; those of
    // a linear curve (equally spaced) by Q_k, k >= 2.
    for (int n = 1; n <= kMaxBezierDegree; ++n) {
        CoefficientVector constant = CoefficientVector::Constant(n + 1, 2.5);
        CoefficientVector linear(n + 1);
        for (int i = 0; i <= n; ++i) {
            linear(i) = -1.0 + 0.75 * i;
        }
        for (int k = 1; k <= 3; ++k) {
            BoundedMatrix gram;
            ASSERT_EQ(bezier_gram_matrix(n, kGramStart, kGramDuration, kGramStart,
                                         kGramStart + kGramDuration + 2.5, k, &gram),
                      MathStatus::kOk);
            const double tolerance = 1e-12 * max_abs(gram) * (n + 1) * 2.5;
            EXPECT_LE((gram * constant).cwiseAbs().maxCoeff(), tolerance) << n << " " << k;
            if (k >= 2) {
                EXPECT_LE((gram * linear).cwiseAbs().maxCoeff(), tolerance) << n << " " << k;
            }
        }
    }
}

TEST(BezierGram, DegenerateAndInvalidInputs) {
    BoundedMatrix gram;
    ASSERT_EQ(bezier_gram_matrix(4, 0.0, 1.0, 0.5, 0.5, 1, &gram), MathStatus::kOk);
    EXPECT_EQ(gram.rows(), 5);
    EXPECT_EQ(max_abs(gram), 0.0);
    ASSERT_EQ(bezier_gram_matrix(2, 0.0, 1.0, 0.0, 1.0, 3, &gram), MathStatus::kOk);
    EXPECT_EQ(gram.rows(), 3);
    EXPECT_EQ(max_abs(gram), 0.0);
    ASSERT_EQ(bezier_gram_matrix(0, 0.0, 1.0, 0.0, 2.0, 0, &gram), MathStatus::kOk);
    EXPECT_DOUBLE_EQ(gram(0, 0), 2.0);

    gram = BoundedMatrix::Constant(2, 2, 42.0);
    EXPECT_EQ(bezier_gram_matrix(8, 0.0, 1.0, 0.0, 1.0, 0, &gram), MathStatus::kInvalidDegree);
    EXPECT_EQ(bezier_gram_matrix(-1, 0.0, 1.0, 0.0, 1.0, 0, &gram), MathStatus::kInvalidDegree);
    EXPECT_EQ(bezier_gram_matrix(3, 0.0, 0.0, 0.0, 1.0, 0, &gram), MathStatus::kInvalidDuration);
    EXPECT_EQ(bezier_gram_matrix(3, 0.0, -2.0, 0.0, 1.0, 0, &gram), MathStatus::kInvalidDuration);
    EXPECT_EQ(bezier_gram_matrix(3, 0.0, kNaN, 0.0, 1.0, 0, &gram), MathStatus::kInvalidDuration);
    EXPECT_EQ(bezier_gram_matrix(3, kNaN, 1.0, 0.0, 1.0, 0, &gram), MathStatus::kNonFiniteInput);
    EXPECT_EQ(bezier_gram_matrix(3, 0.0, 1.0, kNaN, 1.0, 0, &gram), MathStatus::kNonFiniteInput);
    EXPECT_EQ(bezier_gram_matrix(3, 0.0, 1.0, 0.0, kNaN, 0, &gram), MathStatus::kNonFiniteInput);
    EXPECT_EQ(bezier_gram_matrix(3, 0.0, 1.0, 1.0, 0.0, 0, &gram), MathStatus::kInvalidInterval);
    EXPECT_EQ(bezier_gram_matrix(3, 0.0, 1.0, 0.0, 1.0, -1, &gram),
              MathStatus::kInvalidDerivativeOrder);
    EXPECT_EQ(bezier_gram_matrix(3, 0.0, 1.0, 0.0, 1.0, 0, nullptr), MathStatus::kNullOutput);
    EXPECT_EQ(gram.rows(), 2);
    EXPECT_EQ(gram(0, 0), 42.0);
}

TEST(MonomialRow, MatchesDirectFormulaAndDifferences) {
    const double reference = 0.0;
    constexpr double kStep = 1e-5;
    for (int n = 0; n <= kMaxPolynomialDegree; ++n) {
        for (double t : {-2.0, -0.7, 0.0, 0.4, 2.5}) {
            for (int k = 0; k <= 3; ++k) {
                BasisRow row;
                ASSERT_EQ(monomial_basis_row(n, reference, t, k, &row), MathStatus::kOk);
                ASSERT_EQ(row.size(), n + 1);
                for (int j = 0; j <= n; ++j) {
                    const double expected =
                        (j >= k) ? falling_factorial(j, k) * std::pow(t - reference, j - k) : 0.0;
                    EXPECT_NEAR(row(j), expected, 1e-13 * (1.0 + std::abs(expected)));
                }
                if (k >= 1) {
                    BasisRow forward;
                    BasisRow backward;
                    ASSERT_EQ(monomial_basis_row(n, reference, t + kStep, k - 1, &forward),
                              MathStatus::kOk);
                    ASSERT_EQ(monomial_basis_row(n, reference, t - kStep, k - 1, &backward),
                              MathStatus::kOk);
                    const BasisRow difference = (forward - backward) / (2.0 * kStep);
                    EXPECT_LE((row - difference).cwiseAbs().maxCoeff(),
                              1e-7 * (1.0 + row.cwiseAbs().maxCoeff()));
                }
            }
        }
    }
}

TEST(MonomialGram, MatchesQuadratureOnAllIntervals) {
    for (double reference_time : {0.0, 0.8}) {
        for (int n = 0; n <= kMaxPolynomialDegree; ++n) {
            for (const Interval& interval : kMonomialIntervals) {
                for (int k = 0; k <= 3; ++k) {
                    BoundedMatrix gram;
                    {
                        test::EigenNoMallocScope no_malloc;
                        ASSERT_EQ(monomial_gram_matrix(n, reference_time, interval.begin,
                                                       interval.end, k, &gram),
                                  MathStatus::kOk);
                    }
                    const BoundedMatrix reference = quadrature().outer_product_integral(
                        interval.begin, interval.end, n + 1, [n, k, reference_time](double t) {
                            BasisRow row;
                            EXPECT_EQ(monomial_basis_row(n, reference_time, t, k, &row),
                                      MathStatus::kOk);
                            return row;
                        });
                    expect_matrix_near(gram, reference, interval.name, n, k);
                    expect_symmetric_positive_semidefinite(gram);
                }
            }
        }
    }
}

TEST(MonomialGram, MatchesClosedFormForValues) {
    // integral_a^b t^(i+j) dt = (b^(i+j+1) - a^(i+j+1)) / (i+j+1) with t_ref = 0.
    const double a = -2.0;
    const double b = 0.0;
    const int n = kMaxPolynomialDegree;
    BoundedMatrix gram;
    ASSERT_EQ(monomial_gram_matrix(n, 0.0, a, b, 0, &gram), MathStatus::kOk);
    BoundedMatrix expected(n + 1, n + 1);
    for (int i = 0; i <= n; ++i) {
        for (int j = 0; j <= n; ++j) {
            const int p = i + j + 1;
            expected(i, j) = (std::pow(b, p) - std::pow(a, p)) / p;
        }
    }
    expect_matrix_near(gram, expected, "monomial closed form", n, 0);
}

TEST(MonomialGram, DegenerateAndInvalidInputs) {
    BoundedMatrix gram;
    ASSERT_EQ(monomial_gram_matrix(3, 0.0, -1.0, -1.0, 2, &gram), MathStatus::kOk);
    EXPECT_EQ(max_abs(gram), 0.0);
    ASSERT_EQ(monomial_gram_matrix(1, 0.0, -1.0, 0.0, 2, &gram), MathStatus::kOk);
    EXPECT_EQ(gram.rows(), 2);
    EXPECT_EQ(max_abs(gram), 0.0);

    gram = BoundedMatrix::Constant(2, 2, 42.0);
    EXPECT_EQ(monomial_gram_matrix(8, 0.0, -1.0, 0.0, 0, &gram), MathStatus::kInvalidDegree);
    EXPECT_EQ(monomial_gram_matrix(-1, 0.0, -1.0, 0.0, 0, &gram), MathStatus::kInvalidDegree);
    EXPECT_EQ(monomial_gram_matrix(3, kNaN, -1.0, 0.0, 0, &gram), MathStatus::kNonFiniteInput);
    EXPECT_EQ(monomial_gram_matrix(3, 0.0, kNaN, 0.0, 0, &gram), MathStatus::kNonFiniteInput);
    EXPECT_EQ(monomial_gram_matrix(3, 0.0, 0.0, -1.0, 0, &gram), MathStatus::kInvalidInterval);
    EXPECT_EQ(monomial_gram_matrix(3, 0.0, -1.0, 0.0, -1, &gram),
              MathStatus::kInvalidDerivativeOrder);
    EXPECT_EQ(monomial_gram_matrix(3, 0.0, -1.0, 0.0, 0, nullptr), MathStatus::kNullOutput);
    EXPECT_EQ(gram(0, 0), 42.0);

    BasisRow row = BasisRow::Constant(2, 42.0);
    EXPECT_EQ(monomial_basis_row(8, 0.0, 0.0, 0, &row), MathStatus::kInvalidDegree);
    EXPECT_EQ(monomial_basis_row(3, 0.0, kNaN, 0, &row), MathStatus::kNonFiniteInput);
    EXPECT_EQ(monomial_basis_row(3, kNaN, 0.0, 0, &row), MathStatus::kNonFiniteInput);
    EXPECT_EQ(monomial_basis_row(3, 0.0, 0.0, -1, &row), MathStatus::kInvalidDerivativeOrder);
    EXPECT_EQ(monomial_basis_row(3, 0.0, 0.0, 0, nullptr), MathStatus::kNullOutput);
    EXPECT_EQ(row(0), 42.0);
}

}  // namespace
}  // namespace kestrel::math
