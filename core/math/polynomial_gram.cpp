#include "math/polynomial_gram.hpp"

#include <cmath>

namespace kestrel::math {
namespace {

// coefficients[i][p]: coefficient of u^p of basis polynomial i.
struct LocalPolynomials {
    double coefficients[kMaxControlPoints][kMaxControlPoints] = {};
};

// In place: poly (degree current_degree) *= (constant + slope * u).
void multiply_by_linear_factor(double* poly, int current_degree, double constant, double slope) {
    poly[current_degree + 1] = slope * poly[current_degree];
    for (int p = current_degree; p >= 1; --p) {
        poly[p] = constant * poly[p] + slope * poly[p - 1];
    }
    poly[0] = constant * poly[0];
}

// Gram matrix of the k-th u-derivatives of `count` polynomials of degree <= max_power over
// u in [-half_width, half_width].
void gram_of_local_polynomials(const LocalPolynomials& polynomials, int count, int max_power,
                               int derivative_order, double half_width, BoundedMatrix* gram) {
    gram->setZero(count, count);
    if (derivative_order > max_power || !(half_width > 0.0)) {
        return;
    }
    const int derived_max_power = max_power - derivative_order;
    LocalPolynomials derived;
    for (int i = 0; i < count; ++i) {
        for (int p = 0; p <= derived_max_power; ++p) {
            derived.coefficients[i][p] = falling_factorial(p + derivative_order, derivative_order) *
                                         polynomials.coefficients[i][p + derivative_order];
        }
    }
    // moments[m] = integral_{-h}^{h} u^m du: 2 h^(m+1) / (m+1) for even m, 0 for odd m.
    double moments[2 * kMaxControlPoints] = {};
    double power = half_width;
    for (int m = 0; m <= 2 * derived_max_power; ++m) {
        if (m % 2 == 0) {
            moments[m] = 2.0 * power / static_cast<double>(m + 1);
        }
        power *= half_width;
    }
    for (int i = 0; i < count; ++i) {
        for (int j = i; j < count; ++j) {
            double sum = 0.0;
            for (int p = 0; p <= derived_max_power; ++p) {
                for (int q = p % 2; q <= derived_max_power; q += 2) {  // odd p+q vanish
                    sum += derived.coefficients[i][p] * derived.coefficients[j][q] * moments[p + q];
                }
            }
            (*gram)(i, j) = sum;
            (*gram)(j, i) = sum;
        }
    }
}

MathStatus check_interval(double interval_begin, double interval_end) {
    if (!std::isfinite(interval_begin) || !std::isfinite(interval_end)) {
        return MathStatus::kNonFiniteInput;
    }
    if (interval_end < interval_begin) {
        return MathStatus::kInvalidInterval;
    }
    return MathStatus::kOk;
}

}  // namespace

MathStatus bezier_gram_matrix(int degree, double start_time, double duration, double interval_begin,
                              double interval_end, int derivative_order, BoundedMatrix* gram) {
    if (gram == nullptr) {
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
    if (!std::isfinite(start_time)) {
        return MathStatus::kNonFiniteInput;
    }
    const MathStatus interval_status = check_interval(interval_begin, interval_end);
    if (interval_status != MathStatus::kOk) {
        return interval_status;
    }

    const double half_width = 0.5 * (interval_end - interval_begin);
    const double mid_time = interval_begin + half_width;
    // With t = mid_time + u:  s = s_mid + u/T  and  1 - s = (t0 + T - mid_time)/T - u/T.
    const double slope = 1.0 / duration;
    const double s_mid = (mid_time - start_time) / duration;
    const double one_minus_s_mid = (start_time + duration - mid_time) / duration;

    LocalPolynomials basis;
    for (int i = 0; i <= degree; ++i) {
        double* poly = basis.coefficients[i];
        poly[0] = binomial_coefficient(degree, i);
        int current_degree = 0;
        for (int r = 0; r < i; ++r) {
            multiply_by_linear_factor(poly, current_degree++, s_mid, slope);
        }
        for (int r = 0; r < degree - i; ++r) {
            multiply_by_linear_factor(poly, current_degree++, one_minus_s_mid, -slope);
        }
    }
    // u is absolute time, so u-derivatives are already t-derivatives (no extra scaling).
    gram_of_local_polynomials(basis, degree + 1, degree, derivative_order, half_width, gram);
    return MathStatus::kOk;
}

MathStatus monomial_basis_row(int degree, double reference_time, double t, int derivative_order,
                              BasisRow* row) {
    if (row == nullptr) {
        return MathStatus::kNullOutput;
    }
    if (degree < 0 || degree > kMaxPolynomialDegree) {
        return MathStatus::kInvalidDegree;
    }
    if (derivative_order < 0) {
        return MathStatus::kInvalidDerivativeOrder;
    }
    if (!std::isfinite(reference_time) || !std::isfinite(t)) {
        return MathStatus::kNonFiniteInput;
    }
    const double tau = t - reference_time;
    row->setZero(degree + 1);
    double tau_power = 1.0;  // tau^(j - k)
    for (int j = derivative_order; j <= degree; ++j) {
        (*row)(j) = falling_factorial(j, derivative_order) * tau_power;
        tau_power *= tau;
    }
    return MathStatus::kOk;
}

MathStatus monomial_gram_matrix(int degree, double reference_time, double interval_begin,
                                double interval_end, int derivative_order, BoundedMatrix* gram) {
    if (gram == nullptr) {
        return MathStatus::kNullOutput;
    }
    if (degree < 0 || degree > kMaxPolynomialDegree) {
        return MathStatus::kInvalidDegree;
    }
    if (derivative_order < 0) {
        return MathStatus::kInvalidDerivativeOrder;
    }
    if (!std::isfinite(reference_time)) {
        return MathStatus::kNonFiniteInput;
    }
    const MathStatus interval_status = check_interval(interval_begin, interval_end);
    if (interval_status != MathStatus::kOk) {
        return interval_status;
    }

    const double half_width = 0.5 * (interval_end - interval_begin);
    const double tau_mid = (interval_begin + half_width) - reference_time;
    LocalPolynomials basis;
    for (int j = 0; j <= degree; ++j) {
        double* poly = basis.coefficients[j];
        poly[0] = 1.0;
        for (int r = 0; r < j; ++r) {
            multiply_by_linear_factor(poly, r, tau_mid, 1.0);  // (t - t_ref) = tau_mid + u
        }
    }
    gram_of_local_polynomials(basis, degree + 1, degree, derivative_order, half_width, gram);
    return MathStatus::kOk;
}

}  // namespace kestrel::math
