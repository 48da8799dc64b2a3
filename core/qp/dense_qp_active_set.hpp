#pragma once

// DenseQp, part 2 of 2: the active-set factorization (J = L^-T Q, R) and the pieces of one
// dual step. Included from dense_qp_impl.hpp; do not include directly.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

namespace kestrel::qp {

namespace dense_qp_detail {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
// |H_ij - H_ji| allowed, relative to |H|: H is meant to be symmetric up to rounding.
constexpr double kSymmetryTolerance = 1e-10;
// Cholesky pivots below this fraction of |H| mean H is singular or indefinite in practice.
constexpr double kMinPivotRatio = 1e-13;
// Dual-direction entries below this fraction of the largest one are rounding noise; treating
// them as positive would turn a genuine infeasibility into a huge bogus dual step.
constexpr double kDualDirectionNoise = 1e-12;

inline std::size_t at(int index) { return static_cast<std::size_t>(index); }

// Rotation (c, s) with [c s; -s c] [a; b] = [h; 0].
struct Givens {
    double c = 1.0;
    double s = 0.0;
    double h = 0.0;
};

inline Givens make_givens(double a, double b) {
    Givens g;
    g.h = std::hypot(a, b);
    if (g.h > 0.0) {
        g.c = a / g.h;
        g.s = b / g.h;
    }
    return g;
}

// Columns (first, second) <- (c first + s second, -s first + c second).
template <typename Matrix>
void rotate_columns(Matrix& m, int first, int second, const Givens& g) {
    for (Eigen::Index row = 0; row < m.rows(); ++row) {
        const double u = m(row, first);
        const double v = m(row, second);
        m(row, first) = g.c * u + g.s * v;
        m(row, second) = -g.s * u + g.c * v;
    }
}

}  // namespace dense_qp_detail

template <int MaxVars, int MaxEq, int MaxIneq>
void DenseQp<MaxVars, MaxEq, MaxIneq>::project_normal(int id) {
    for (int k = 0; k < num_vars_; ++k) projection_(k) = j_.col(k).dot(normals_.col(id));
}

template <int MaxVars, int MaxEq, int MaxIneq>
bool DenseQp<MaxVars, MaxEq, MaxIneq>::projection_is_dependent(double tolerance) const {
    const double outside = projection_.tail(num_vars_ - num_active_).norm();
    return outside <= tolerance * projection_.norm();
}

template <int MaxVars, int MaxEq, int MaxIneq>
void DenseQp<MaxVars, MaxEq, MaxIneq>::add_active(int id, double multiplier) {
    using namespace dense_qp_detail;
    // Rotate J' n so that only its first q+1 entries remain; that is R's new column.
    const int q = num_active_;
    for (int k = num_vars_ - 1; k > q; --k) {
        if (projection_(k) == 0.0) continue;
        const Givens g = make_givens(projection_(k - 1), projection_(k));
        projection_(k - 1) = g.h;
        projection_(k) = 0.0;
        rotate_columns(j_, k - 1, k, g);
    }
    for (int row = 0; row <= q; ++row) r_(row, q) = projection_(row);
    active_ids_[at(q)] = id;
    multipliers_(q) = multiplier;
    is_active_[at(id)] = true;
    num_active_ = q + 1;
}

template <int MaxVars, int MaxEq, int MaxIneq>
void DenseQp<MaxVars, MaxEq, MaxIneq>::drop_active(int position) {
    using namespace dense_qp_detail;
    const int q = num_active_;
    is_active_[at(active_ids_[at(position)])] = false;
    for (int k = position; k + 1 < q; ++k) {
        active_ids_[at(k)] = active_ids_[at(k + 1)];
        multipliers_(k) = multipliers_(k + 1);
        for (int row = 0; row <= k + 1; ++row) r_(row, k) = r_(row, k + 1);
    }
    for (int row = 0; row < q; ++row) r_(row, q - 1) = 0.0;
    // R is now Hessenberg from `position` on; restore the triangle row pair by row pair and
    // apply each rotation to the matching columns of J so that J' N = [R; 0] keeps holding.
    for (int k = position; k + 1 < q; ++k) {
        const Givens g = make_givens(r_(k, k), r_(k + 1, k));
        r_(k, k) = g.h;
        r_(k + 1, k) = 0.0;
        for (int col = k + 1; col + 1 < q; ++col) {
            const double upper = r_(k, col);
            const double lower = r_(k + 1, col);
            r_(k, col) = g.c * upper + g.s * lower;
            r_(k + 1, col) = -g.s * upper + g.c * lower;
        }
        rotate_columns(j_, k, k + 1, g);
    }
    multipliers_(q - 1) = 0.0;
    num_active_ = q - 1;
}

template <int MaxVars, int MaxEq, int MaxIneq>
void DenseQp<MaxVars, MaxEq, MaxIneq>::seed_active(int id, double dependence_tolerance) {
    if (is_active_[dense_qp_detail::at(id)] || num_active_ >= num_vars_) return;
    project_normal(id);
    if (!projection_is_dependent(dependence_tolerance)) add_active(id, 0.0);
}

template <int MaxVars, int MaxEq, int MaxIneq>
void DenseQp<MaxVars, MaxEq, MaxIneq>::compute_point_on_active_set() {
    // Minimiser of the objective with the active constraints as equalities, from J and R:
    //   w = R^-T beta_A,  x = J1 w - J2 J2' f,  multipliers = R^-1 (J1' f + w).
    const int n = num_vars_;
    const int q = num_active_;
    for (int i = 0; i < q; ++i) {
        double sum = bounds_(active_ids_[dense_qp_detail::at(i)]);
        for (int k = 0; k < i; ++k) sum -= r_(k, i) * work_(k);
        work_(i) = sum / r_(i, i);
    }
    for (int k = 0; k < n; ++k) projection_(k) = j_.col(k).dot(linear_);
    x_.setZero(n);
    for (int k = 0; k < q; ++k) x_ += work_(k) * j_.col(k);
    for (int k = q; k < n; ++k) x_ -= projection_(k) * j_.col(k);
    for (int k = 0; k < q; ++k) projection_(k) += work_(k);
    solve_dual_direction();
    multipliers_.head(q) = dual_direction_.head(q);
}

template <int MaxVars, int MaxEq, int MaxIneq>
void DenseQp<MaxVars, MaxEq, MaxIneq>::solve_dual_direction() {
    // Back substitution R r = (J' n)_head.
    for (int i = num_active_ - 1; i >= 0; --i) {
        double sum = projection_(i);
        for (int k = i + 1; k < num_active_; ++k) sum -= r_(i, k) * dual_direction_(k);
        dual_direction_(i) = sum / r_(i, i);
    }
}

template <int MaxVars, int MaxEq, int MaxIneq>
void DenseQp<MaxVars, MaxEq, MaxIneq>::compute_primal_direction() {
    primal_step_.setZero(num_vars_);
    for (int k = num_active_; k < num_vars_; ++k) primal_step_ += projection_(k) * j_.col(k);
}

template <int MaxVars, int MaxEq, int MaxIneq>
int DenseQp<MaxVars, MaxEq, MaxIneq>::find_blocking_constraint(double& max_step) const {
    using namespace dense_qp_detail;
    double largest = 0.0;
    for (int k = 0; k < num_active_; ++k) largest = std::max(largest, std::abs(dual_direction_(k)));
    const double threshold = kDualDirectionNoise * largest;
    int blocking = -1;
    max_step = kInfinity;
    for (int k = 0; k < num_active_; ++k) {
        if (is_equality(active_ids_[at(k)]) || !(dual_direction_(k) > threshold)) continue;
        const double ratio = multipliers_(k) / dual_direction_(k);
        if (ratio < max_step) {
            max_step = ratio;
            blocking = k;
        }
    }
    return blocking;
}

template <int MaxVars, int MaxEq, int MaxIneq>
void DenseQp<MaxVars, MaxEq, MaxIneq>::take_dual_step(double step) {
    for (int k = 0; k < num_active_; ++k) {
        multipliers_(k) -= step * dual_direction_(k);
        // Rounding may leave -1e-17 on the blocking constraint; keep inequality signs exact.
        if (!is_equality(active_ids_[dense_qp_detail::at(k)]) && multipliers_(k) < 0.0) {
            multipliers_(k) = 0.0;
        }
    }
}

}  // namespace kestrel::qp
