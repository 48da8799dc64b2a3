#pragma once

// Bernstein basis of degree n <= kMaxBezierDegree: values and derivatives at any parameter s
// (s outside [0, 1] is polynomial extrapolation), time-scaled rows for least-squares / QP
// assembly, and the difference matrices that map control points to hodograph control points.
//
// All storage is fixed-capacity Eigen (no heap). Every routine validates its arguments and
// returns a MathStatus; outputs are written only on kOk.

#include <Eigen/Core>

#include "math/math_status.hpp"

namespace kestrel::math {

constexpr int kMaxBezierDegree = 7;
constexpr int kMaxControlPoints = kMaxBezierDegree + 1;
// The monomial baseline shares the capacity so both regressors use the same row/matrix types.
constexpr int kMaxPolynomialDegree = kMaxBezierDegree;
// Up to 2n so products of two degree-n Bernstein polynomials can be expressed as well.
constexpr int kMaxBinomialN = 2 * kMaxBezierDegree;

// Row of basis-function values (one entry per coefficient); size() == degree + 1.
using BasisRow = Eigen::Matrix<double, 1, Eigen::Dynamic, Eigen::RowMajor, 1, kMaxControlPoints>;
// Coefficient column (e.g. 1-D control points or monomial coefficients).
using CoefficientVector =
    Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxControlPoints, 1>;
// Gram matrices, conversion matrices and difference matrices (rows/cols <= 8).
using BoundedMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor,
                                    kMaxControlPoints, kMaxControlPoints>;

namespace detail {

struct BinomialTable {
    double value[kMaxBinomialN + 1][kMaxBinomialN + 1];
};

constexpr BinomialTable make_binomial_table() {
    BinomialTable table{};
    for (int n = 0; n <= kMaxBinomialN; ++n) {
        table.value[n][0] = 1.0;
        for (int k = 1; k <= n; ++k) {
            const double upper_right = (k <= n - 1) ? table.value[n - 1][k] : 0.0;
            table.value[n][k] = table.value[n - 1][k - 1] + upper_right;
        }
    }
    return table;
}

inline constexpr BinomialTable kBinomialTable = make_binomial_table();

}  // namespace detail

// C(n, k) for 0 <= k <= n <= kMaxBinomialN; 0 outside that range (the usual convention).
constexpr double binomial_coefficient(int n, int k) {
    return (n < 0 || n > kMaxBinomialN || k < 0 || k > n) ? 0.0
                                                          : detail::kBinomialTable.value[n][k];
}

// n! / (n - k)! = n (n-1) ... (n-k+1): the factor produced by k differentiations of s^n.
// Returns 1 for k <= 0.
constexpr double falling_factorial(int n, int k) {
    double product = 1.0;
    for (int i = 0; i < k; ++i) {
        product *= static_cast<double>(n - i);
    }
    return product;
}

constexpr bool is_valid_bezier_degree(int degree) {
    return degree >= 0 && degree <= kMaxBezierDegree;
}

// d^k/ds^k b_n^i(s) for i = 0..n (k = derivative_order; k = 0 gives the values). For k > n the
// row is all zeros. Fails on invalid degree, negative order, non-finite s or null output.
MathStatus bernstein_basis(int degree, double s, int derivative_order, BasisRow* basis);

// Row r such that d^k B/dt^k (t) = r * c for a Bezier curve of degree n on
// [start_time, start_time + duration]: the s-derivative row scaled by duration^-k.
// Any t is accepted (extrapolation outside the span).
MathStatus bezier_basis_row(int degree, double start_time, double duration, double t,
                            int derivative_order, BasisRow* row);

// (n+1)x(n+1) matrix M with b_n^i(s) = sum_p M(i, p) s^p, so monomial coefficients in s are
// a = M^T c. Entries: M(i, p) = (-1)^(p-i) C(n, i) C(n-i, p-i) for p >= i, else 0.
MathStatus bernstein_to_monomial_matrix(int degree, BoundedMatrix* conversion);

// Matrix D_k mapping control points c (n+1, one column per axis) to the control points of the
// k-th time derivative (a degree n-k Bezier curve on the same span): D_k c, where
//   D_k = n!/(n-k)! / T^k * (k-th forward difference).
// k = 1: rows (n/T)(c_{i+1} - c_i); k = 2: n(n-1)/T^2 (c_{i+2} - 2c_{i+1} + c_i).
// Size (n-k+1) x (n+1) for k <= n; for k > n the derivative is identically zero and the result
// is a 1 x (n+1) zero row (a degree-0 zero curve). Rows are ready for QP bounds C x <= d.
MathStatus bezier_derivative_matrix(int degree, double duration, int derivative_order,
                                    BoundedMatrix* derivative_matrix);

}  // namespace kestrel::math
