// Lets the tests assert that core/math never touches the heap.
#ifndef EIGEN_RUNTIME_NO_MALLOC
#define EIGEN_RUNTIME_NO_MALLOC
#endif
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "eigen_no_malloc.hpp"
#include "math/bernstein.hpp"
#include "math/constants.hpp"

namespace kestrel::math {
namespace {

// Fails the test (via Eigen's assert) if anything in scope allocates on the heap.
using kestrel::math::kInf;
using kestrel::math::kNaN;
// Parameters inside, at the ends of, and outside [0, 1] (extrapolation up to s ~ 2.7).
constexpr double kParameters[] = {-1.3, -0.2, 0.0, 0.25, 0.5, 0.9, 1.0, 1.7, 2.72};

static_assert(binomial_coefficient(7, 3) == 35.0, "binomial table");
static_assert(binomial_coefficient(14, 7) == 3432.0, "binomial table reaches 2n");
static_assert(binomial_coefficient(5, 6) == 0.0 && binomial_coefficient(-1, 0) == 0.0, "range");
static_assert(falling_factorial(7, 3) == 210.0 && falling_factorial(4, 0) == 1.0, "falling");

double direct_bernstein(int n, int i, double s) {
    return binomial_coefficient(n, i) * std::pow(s, i) * std::pow(1.0 - s, n - i);
}

TEST(Binomial, MatchesFactorialFormula) {
    for (int n = 0; n <= kMaxBinomialN; ++n) {
        for (int k = 0; k <= n; ++k) {
            const double expected =
                std::tgamma(n + 1.0) / (std::tgamma(k + 1.0) * std::tgamma(n - k + 1.0));
            EXPECT_NEAR(binomial_coefficient(n, k), expected, 1e-9 * expected) << n << "," << k;
        }
    }
}

TEST(Bernstein, PartitionOfUnityAndDerivativesSumToZero) {
    test::EigenNoMallocScope no_malloc;
    for (int n = 0; n <= kMaxBezierDegree; ++n) {
        for (double s : kParameters) {
            for (int k = 0; k <= 3; ++k) {
                BasisRow basis;
                ASSERT_EQ(bernstein_basis(n, s, k, &basis), MathStatus::kOk);
                ASSERT_EQ(basis.size(), n + 1);
                // Tolerance relative to the sum of magnitudes (large when extrapolating).
                const double expected = (k == 0) ? 1.0 : 0.0;
                EXPECT_NEAR(basis.sum(), expected, 1e-13 * (1.0 + basis.cwiseAbs().sum()))
                    << "n=" << n << " s=" << s << " k=" << k;
            }
        }
    }
}

TEST(Bernstein, ValuesMatchClosedForm) {
    for (int n = 0; n <= kMaxBezierDegree; ++n) {
        for (double s : kParameters) {
            BasisRow basis;
            ASSERT_EQ(bernstein_basis(n, s, 0, &basis), MathStatus::kOk);
            for (int i = 0; i <= n; ++i) {
                const double expected = direct_bernstein(n, i, s);
                EXPECT_NEAR(basis(i), expected, 1e-13 * (1.0 + std::abs(expected)));
            }
        }
    }
}

TEST(Bernstein, EndpointInterpolation) {
    for (int n = 0; n <= kMaxBezierDegree; ++n) {
        BasisRow at_start;
        BasisRow at_end;
        ASSERT_EQ(bernstein_basis(n, 0.0, 0, &at_start), MathStatus::kOk);
        ASSERT_EQ(bernstein_basis(n, 1.0, 0, &at_end), MathStatus::kOk);
        for (int i = 0; i <= n; ++i) {
            EXPECT_EQ(at_start(i), i == 0 ? 1.0 : 0.0);
            EXPECT_EQ(at_end(i), i == n ? 1.0 : 0.0);
        }
    }
}

TEST(Bernstein, DerivativesMatchCentralDifferences) {
    // Each order is checked against a central difference of the order below it:
    // truncation ~h^2 |f'''| ~ 1e-10 and rounding ~eps/h ~ 1e-11, times the basis scale.
    constexpr double kStep = 1e-5;
    for (int n = 1; n <= kMaxBezierDegree; ++n) {
        for (double s : kParameters) {
            for (int k = 1; k <= 3; ++k) {
                BasisRow derivative;
                BasisRow forward;
                BasisRow backward;
                ASSERT_EQ(bernstein_basis(n, s, k, &derivative), MathStatus::kOk);
                ASSERT_EQ(bernstein_basis(n, s + kStep, k - 1, &forward), MathStatus::kOk);
                ASSERT_EQ(bernstein_basis(n, s - kStep, k - 1, &backward), MathStatus::kOk);
                const double scale =
                    1.0 + forward.cwiseAbs().maxCoeff() + derivative.cwiseAbs().maxCoeff();
                for (int i = 0; i <= n; ++i) {
                    const double difference = (forward(i) - backward(i)) / (2.0 * kStep);
                    EXPECT_NEAR(derivative(i), difference, 1e-7 * scale)
                        << "n=" << n << " s=" << s << " k=" << k << " i=" << i;
                }
            }
        }
    }
}

TEST(Bernstein, OrderAboveDegreeIsZero) {
    for (int n = 0; n <= kMaxBezierDegree; ++n) {
        BasisRow basis;
        ASSERT_EQ(bernstein_basis(n, 0.3, n + 1, &basis), MathStatus::kOk);
        EXPECT_EQ(basis.size(), n + 1);
        EXPECT_EQ(basis.cwiseAbs().maxCoeff(), 0.0);
    }
}

TEST(Bernstein, InvalidArgumentsRejectedAndOutputUntouched) {
    BasisRow basis = BasisRow::Constant(3, 42.0);
    EXPECT_EQ(bernstein_basis(-1, 0.5, 0, &basis), MathStatus::kInvalidDegree);
    EXPECT_EQ(bernstein_basis(kMaxBezierDegree + 1, 0.5, 0, &basis), MathStatus::kInvalidDegree);
    EXPECT_EQ(bernstein_basis(3, 0.5, -1, &basis), MathStatus::kInvalidDerivativeOrder);
    EXPECT_EQ(bernstein_basis(3, kNaN, 0, &basis), MathStatus::kNonFiniteInput);
    EXPECT_EQ(bernstein_basis(3, kInf, 0, &basis), MathStatus::kNonFiniteInput);
    EXPECT_EQ(bernstein_basis(3, 0.5, 0, nullptr), MathStatus::kNullOutput);
    EXPECT_EQ(basis.size(), 3);
    EXPECT_EQ(basis(0), 42.0);

    EXPECT_EQ(bezier_basis_row(3, 0.0, 0.0, 0.5, 0, &basis), MathStatus::kInvalidDuration);
    EXPECT_EQ(bezier_basis_row(3, 0.0, -1.0, 0.5, 0, &basis), MathStatus::kInvalidDuration);
    EXPECT_EQ(bezier_basis_row(3, 0.0, kNaN, 0.5, 0, &basis), MathStatus::kInvalidDuration);
    EXPECT_EQ(bezier_basis_row(3, 0.0, kInf, 0.5, 0, &basis), MathStatus::kInvalidDuration);
    EXPECT_EQ(bezier_basis_row(3, kNaN, 1.0, 0.5, 0, &basis), MathStatus::kNonFiniteInput);
    EXPECT_EQ(bezier_basis_row(3, 0.0, 1.0, kNaN, 0, &basis), MathStatus::kNonFiniteInput);
    EXPECT_EQ(bezier_basis_row(3, 0.0, 1e-300, 1e300, 0, &basis), MathStatus::kNonFiniteInput);
    EXPECT_EQ(bezier_basis_row(8, 0.0, 1.0, 0.5, 0, &basis), MathStatus::kInvalidDegree);
    EXPECT_EQ(bezier_basis_row(3, 0.0, 1.0, 0.5, -2, &basis), MathStatus::kInvalidDerivativeOrder);
    EXPECT_EQ(bezier_basis_row(3, 0.0, 1.0, 0.5, 0, nullptr), MathStatus::kNullOutput);
    EXPECT_EQ(basis(0), 42.0);

    BoundedMatrix matrix = BoundedMatrix::Constant(2, 2, 42.0);
    EXPECT_EQ(bernstein_to_monomial_matrix(8, &matrix), MathStatus::kInvalidDegree);
    EXPECT_EQ(bernstein_to_monomial_matrix(2, nullptr), MathStatus::kNullOutput);
    EXPECT_EQ(bezier_derivative_matrix(8, 1.0, 1, &matrix), MathStatus::kInvalidDegree);
    EXPECT_EQ(bezier_derivative_matrix(3, 0.0, 1, &matrix), MathStatus::kInvalidDuration);
    EXPECT_EQ(bezier_derivative_matrix(3, kNaN, 1, &matrix), MathStatus::kInvalidDuration);
    EXPECT_EQ(bezier_derivative_matrix(3, 1.0, -1, &matrix), MathStatus::kInvalidDerivativeOrder);
    EXPECT_EQ(bezier_derivative_matrix(3, 1.0, 1, nullptr), MathStatus::kNullOutput);
    EXPECT_EQ(matrix(0, 0), 42.0);
}

TEST(Bernstein, TimeRowIsScaledParameterRow) {
    test::EigenNoMallocScope no_malloc;
    const double start = 0.4;
    const double duration = 1.45;
    for (int n = 0; n <= kMaxBezierDegree; ++n) {
        for (double s : kParameters) {
            for (int k = 0; k <= 3; ++k) {
                BasisRow in_s;
                BasisRow in_t;
                ASSERT_EQ(bernstein_basis(n, s, k, &in_s), MathStatus::kOk);
                ASSERT_EQ(bezier_basis_row(n, start, duration, start + s * duration, k, &in_t),
                          MathStatus::kOk);
                const double time_scale = std::pow(duration, -k);
                for (int i = 0; i <= n; ++i) {
                    EXPECT_NEAR(in_t(i), in_s(i) * time_scale,
                                1e-12 * (1.0 + std::abs(in_s(i) * time_scale)));
                }
            }
        }
    }
}

TEST(Bernstein, MonomialConversionReproducesBasis) {
    for (int n = 0; n <= kMaxBezierDegree; ++n) {
        BoundedMatrix conversion;
        ASSERT_EQ(bernstein_to_monomial_matrix(n, &conversion), MathStatus::kOk);
        ASSERT_EQ(conversion.rows(), n + 1);
        for (double s : kParameters) {
            BasisRow basis;
            ASSERT_EQ(bernstein_basis(n, s, 0, &basis), MathStatus::kOk);
            for (int i = 0; i <= n; ++i) {
                double value = 0.0;
                for (int p = n; p >= 0; --p) {
                    value = value * s + conversion(i, p);
                }
                EXPECT_NEAR(value, basis(i), 1e-11 * (1.0 + std::abs(basis(i))));
            }
        }
    }
}

TEST(Bernstein, DerivativeMatrixStructure) {
    const double duration = 1.45;
    for (int n = 0; n <= kMaxBezierDegree; ++n) {
        BoundedMatrix identity;
        ASSERT_EQ(bezier_derivative_matrix(n, duration, 0, &identity), MathStatus::kOk);
        EXPECT_TRUE(identity.isIdentity(0.0));

        BoundedMatrix velocity;
        ASSERT_EQ(bezier_derivative_matrix(n, duration, 1, &velocity), MathStatus::kOk);
        if (n == 0) {
            EXPECT_EQ(velocity.rows(), 1);
            EXPECT_EQ(velocity.cwiseAbs().maxCoeff(), 0.0);
            continue;
        }
        ASSERT_EQ(velocity.rows(), n);
        ASSERT_EQ(velocity.cols(), n + 1);
        for (int r = 0; r < n; ++r) {
            EXPECT_DOUBLE_EQ(velocity(r, r), -n / duration);
            EXPECT_DOUBLE_EQ(velocity(r, r + 1), n / duration);
            EXPECT_DOUBLE_EQ(velocity.row(r).sum(), 0.0);
        }
        if (n >= 2) {
            BoundedMatrix acceleration;
            ASSERT_EQ(bezier_derivative_matrix(n, duration, 2, &acceleration), MathStatus::kOk);
            ASSERT_EQ(acceleration.rows(), n - 1);
            const double scale = n * (n - 1) / (duration * duration);
            for (int r = 0; r < n - 1; ++r) {
                EXPECT_NEAR(acceleration(r, r), scale, 1e-14 * scale);
                EXPECT_NEAR(acceleration(r, r + 1), -2.0 * scale, 1e-14 * scale);
                EXPECT_NEAR(acceleration(r, r + 2), scale, 1e-14 * scale);
            }
        }
    }
}

}  // namespace
}  // namespace kestrel::math
