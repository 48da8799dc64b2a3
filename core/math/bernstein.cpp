#include "math/bernstein.hpp"

#include <cmath>

namespace kestrel::math {
namespace {

// (-1)^exponent for exponent >= 0.
double alternating_sign(int exponent) { return (exponent % 2 == 0) ? 1.0 : -1.0; }

// values[i] = b_m^i(s), i = 0..m, via the triangle recurrence
//   b_m^i = (1 - s) b_{m-1}^i + s b_{m-1}^{i-1}.
// Only products of s and (1 - s) appear, so there is no cancellation for s in [0, 1] and the
// result is the exact polynomial (up to rounding) outside it.
void bernstein_values(int m, double s, double* values) {
    const double one_minus_s = 1.0 - s;
    values[0] = 1.0;
    for (int r = 1; r <= m; ++r) {
        values[r] = s * values[r - 1];
        for (int i = r - 1; i >= 1; --i) {
            values[i] = one_minus_s * values[i] + s * values[i - 1];
        }
        values[0] = one_minus_s * values[0];
    }
}

// Uses B^(k)(s) = n!/(n-k)! sum_j (Delta^k c)_j b_{n-k}^j(s) with
// (Delta^k c)_j = sum_l (-1)^(k-l) C(k, l) c_{j+l}; collects the coefficient of each c_i.
void bernstein_derivatives(int n, double s, int k, double* derivatives) {
    for (int i = 0; i <= n; ++i) {
        derivatives[i] = 0.0;
    }
    if (k > n) {
        return;
    }
    double lower[kMaxControlPoints];
    bernstein_values(n - k, s, lower);
    const double scale = falling_factorial(n, k);
    for (int j = 0; j <= n - k; ++j) {
        for (int l = 0; l <= k; ++l) {
            derivatives[j + l] += alternating_sign(k - l) * binomial_coefficient(k, l) * lower[j];
        }
    }
    for (int i = 0; i <= n; ++i) {
        derivatives[i] *= scale;
    }
}

MathStatus check_basis_arguments(int degree, double s, int derivative_order, const void* out) {
    if (out == nullptr) {
        return MathStatus::kNullOutput;
    }
    if (!is_valid_bezier_degree(degree)) {
        return MathStatus::kInvalidDegree;
    }
    if (derivative_order < 0) {
        return MathStatus::kInvalidDerivativeOrder;
    }
    if (!std::isfinite(s)) {
        return MathStatus::kNonFiniteInput;
    }
    return MathStatus::kOk;
}

}  // namespace

MathStatus bernstein_basis(int degree, double s, int derivative_order, BasisRow* basis) {
    const MathStatus status = check_basis_arguments(degree, s, derivative_order, basis);
    if (status != MathStatus::kOk) {
        return status;
    }
    double derivatives[kMaxControlPoints];
    bernstein_derivatives(degree, s, derivative_order, derivatives);
    basis->resize(degree + 1);
    for (int i = 0; i <= degree; ++i) {
        (*basis)(i) = derivatives[i];
    }
    return MathStatus::kOk;
}

MathStatus bezier_basis_row(int degree, double start_time, double duration, double t,
                            int derivative_order, BasisRow* row) {
    if (row == nullptr) {
        return MathStatus::kNullOutput;
    }
    if (!std::isfinite(duration) || !(duration > 0.0)) {
        return MathStatus::kInvalidDuration;
    }
    if (!std::isfinite(start_time) || !std::isfinite(t)) {
        return MathStatus::kNonFiniteInput;
    }
    const double s = (t - start_time) / duration;
    const MathStatus status = check_basis_arguments(degree, s, derivative_order, row);
    if (status != MathStatus::kOk) {
        return status;
    }
    double derivatives[kMaxControlPoints];
    bernstein_derivatives(degree, s, derivative_order, derivatives);
    // Chain rule: d/dt = (1/T) d/ds. The loop stops past the degree because the row is already
    // zero there, which also bounds the work for absurd orders.
    double time_scale = 1.0;
    for (int i = 0; i < derivative_order && i <= degree; ++i) {
        time_scale /= duration;
    }
    row->resize(degree + 1);
    for (int i = 0; i <= degree; ++i) {
        (*row)(i) = derivatives[i] * time_scale;
    }
    return MathStatus::kOk;
}

MathStatus bernstein_to_monomial_matrix(int degree, BoundedMatrix* conversion) {
    if (conversion == nullptr) {
        return MathStatus::kNullOutput;
    }
    if (!is_valid_bezier_degree(degree)) {
        return MathStatus::kInvalidDegree;
    }
    conversion->setZero(degree + 1, degree + 1);
    for (int i = 0; i <= degree; ++i) {
        for (int p = i; p <= degree; ++p) {
            (*conversion)(i, p) = alternating_sign(p - i) * binomial_coefficient(degree, i) *
                                  binomial_coefficient(degree - i, p - i);
        }
    }
    return MathStatus::kOk;
}

MathStatus bezier_derivative_matrix(int degree, double duration, int derivative_order,
                                    BoundedMatrix* derivative_matrix) {
    if (derivative_matrix == nullptr) {
        return MathStatus::kNullOutput;
    }
    if (!is_valid_bezier_degree(degree)) {
        return MathStatus::kInvalidDegree;
    }
    if (!std::isfinite(duration) || !(duration > 0.0)) {
        return MathStatus::kInvalidDuration;
    }
    if (derivative_order < 0) {
        return MathStatus::kInvalidDerivativeOrder;
    }
    if (derivative_order > degree) {
        derivative_matrix->setZero(1, degree + 1);
        return MathStatus::kOk;
    }
    const int k = derivative_order;
    double scale = falling_factorial(degree, k);
    for (int i = 0; i < k; ++i) {
        scale /= duration;
    }
    const int rows = degree - k + 1;
    derivative_matrix->setZero(rows, degree + 1);
    for (int row = 0; row < rows; ++row) {
        for (int l = 0; l <= k; ++l) {
            (*derivative_matrix)(row, row + l) =
                scale * alternating_sign(k - l) * binomial_coefficient(k, l);
        }
    }
    return MathStatus::kOk;
}

}  // namespace kestrel::math
