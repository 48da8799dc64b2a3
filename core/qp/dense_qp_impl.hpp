#pragma once

// DenseQp, part 1 of 2: factor, input checks, the main loop, constraint evaluation and result
// assembly. Included at the end of dense_qp.hpp; do not include directly.

#include <algorithm>
#include <cmath>
#include <limits>

#include "qp/dense_qp_active_set.hpp"

namespace kestrel::qp {

template <int MaxVars, int MaxEq, int MaxIneq>
template <typename DerivedH>
QpStatus DenseQp<MaxVars, MaxEq, MaxIneq>::factor(const Eigen::MatrixBase<DerivedH>& hessian) {
    using namespace dense_qp_detail;
    factored_ = false;
    num_vars_ = 0;
    if (hessian.rows() < 1 || hessian.rows() > MaxVars || hessian.cols() != hessian.rows()) {
        return QpStatus::BadInput;
    }
    if (!hessian.allFinite()) return QpStatus::BadInput;
    const int n = static_cast<int>(hessian.rows());
    hessian_ = hessian;
    const double norm = kkt_detail::matrix_inf_norm(hessian_);
    if (!(norm > 0.0)) return QpStatus::BadInput;
    for (int i = 0; i < n; ++i) {
        for (int k = 0; k < i; ++k) {
            if (std::abs(hessian_(i, k) - hessian_(k, i)) > kSymmetryTolerance * norm) {
                return QpStatus::BadInput;
            }
        }
    }

    // Cholesky H = L L' of the lower triangle, L kept in j_ (scratch until the first solve).
    Hessian& chol = j_;
    chol.setZero(n, n);
    for (int col = 0; col < n; ++col) {
        double pivot = hessian_(col, col);
        for (int k = 0; k < col; ++k) pivot -= chol(col, k) * chol(col, k);
        if (!(pivot > kMinPivotRatio * norm)) return QpStatus::BadInput;
        chol(col, col) = std::sqrt(pivot);
        for (int row = col + 1; row < n; ++row) {
            double sum = hessian_(row, col);
            for (int k = 0; k < col; ++k) sum -= chol(row, k) * chol(col, k);
            chol(row, col) = sum / chol(col, col);
        }
    }
    // L^-T column by column from L' X = I (X upper triangular).
    inv_chol_t_.setZero(n, n);
    for (int col = 0; col < n; ++col) {
        inv_chol_t_(col, col) = 1.0 / chol(col, col);
        for (int row = col - 1; row >= 0; --row) {
            double sum = 0.0;
            for (int k = row + 1; k <= col; ++k) sum += chol(k, row) * inv_chol_t_(k, col);
            inv_chol_t_(row, col) = -sum / chol(row, row);
        }
    }
    num_vars_ = n;
    factored_ = true;
    return QpStatus::Optimal;
}

template <int MaxVars, int MaxEq, int MaxIneq>
template <typename DF, typename DA, typename DB, typename DC, typename DD>
QpStatus DenseQp<MaxVars, MaxEq, MaxIneq>::solve(
    const Eigen::MatrixBase<DF>& linear, const Eigen::MatrixBase<DA>& eq_matrix,
    const Eigen::MatrixBase<DB>& eq_rhs, const Eigen::MatrixBase<DC>& ineq_matrix,
    const Eigen::MatrixBase<DD>& ineq_rhs, const QpOptions& options, Result& result,
    const ActiveSet* warm_start, const Vector* feasible_fallback) {
    const bool options_ok =
        options.max_iterations >= 0 && options.feasibility_tolerance >= 0.0 &&
        options.dependence_tolerance >= 0.0 && options.acceptance_tolerance >= 0.0 &&
        std::isfinite(options.feasibility_tolerance) &&
        std::isfinite(options.dependence_tolerance) && std::isfinite(options.acceptance_tolerance);
    if (!options_ok || !load_problem(linear, eq_matrix, eq_rhs, ineq_matrix, ineq_rhs)) {
        return finish_bad_input(result);
    }
    return run(options, result, warm_start, feasible_fallback);
}

template <int MaxVars, int MaxEq, int MaxIneq>
template <typename DF, typename DA, typename DB, typename DC, typename DD>
bool DenseQp<MaxVars, MaxEq, MaxIneq>::load_problem(const Eigen::MatrixBase<DF>& linear,
                                                    const Eigen::MatrixBase<DA>& eq_matrix,
                                                    const Eigen::MatrixBase<DB>& eq_rhs,
                                                    const Eigen::MatrixBase<DC>& ineq_matrix,
                                                    const Eigen::MatrixBase<DD>& ineq_rhs) {
    if (!factored_) return false;
    const Eigen::Index n = num_vars_;
    const Eigen::Index ne = eq_matrix.rows();
    const Eigen::Index ni = ineq_matrix.rows();
    const bool sizes_ok = linear.rows() == n && linear.cols() == 1 && ne <= MaxEq &&
                          (ne == 0 || eq_matrix.cols() == n) && eq_rhs.rows() == ne &&
                          eq_rhs.cols() == 1 && ni <= MaxIneq &&
                          (ni == 0 || ineq_matrix.cols() == n) && ineq_rhs.rows() == ni &&
                          ineq_rhs.cols() == 1;
    if (!sizes_ok) return false;
    if (!linear.allFinite() || !eq_matrix.allFinite() || !eq_rhs.allFinite() ||
        !ineq_matrix.allFinite() || !ineq_rhs.allFinite()) {
        return false;
    }
    num_eq_ = static_cast<int>(ne);
    num_ineq_ = static_cast<int>(ni);
    linear_ = linear;
    normals_.resize(n, ne + ni);
    bounds_.resize(ne + ni);
    if (ne > 0) {
        normals_.leftCols(ne) = -eq_matrix.transpose();
        bounds_.head(ne) = -eq_rhs;
    }
    if (ni > 0) {
        normals_.rightCols(ni) = -ineq_matrix.transpose();
        bounds_.tail(ni) = -ineq_rhs;
    }
    normal_norms_.resize(ne + ni);
    for (Eigen::Index id = 0; id < ne + ni; ++id) normal_norms_(id) = normals_.col(id).norm();
    return true;
}

template <int MaxVars, int MaxEq, int MaxIneq>
QpStatus DenseQp<MaxVars, MaxEq, MaxIneq>::run(const QpOptions& options, Result& result,
                                               const ActiveSet* warm_start,
                                               const Vector* feasible_fallback) {
    using namespace dense_qp_detail;
    const int n = num_vars_;
    j_ = inv_chol_t_;
    r_.setZero(n, n);
    multipliers_.setZero(n);
    projection_.setZero(n);
    primal_step_.setZero(n);
    dual_direction_.setZero(n);
    work_.setZero(n);
    num_active_ = 0;
    is_active_.fill(false);

    // Start-up: equalities, then the warm-start guesses, enter the factorization as equalities
    // (dependent ones are skipped) and x is the minimiser on that set.
    for (int id = 0; id < num_eq_; ++id) seed_active(id, options.dependence_tolerance);
    if (warm_start != nullptr) {
        if (warm_start->count < 0 || warm_start->count > MaxIneq) return finish_bad_input(result);
        for (int k = 0; k < warm_start->count; ++k) {
            const int index = warm_start->indices[at(k)];
            if (index < 0 || index >= num_ineq_) return finish_bad_input(result);
            seed_active(num_eq_ + index, options.dependence_tolerance);
        }
    }
    compute_point_on_active_set();
    // A skipped equality is a combination of kept ones; it must then hold at x as well.
    for (int id = 0; id < num_eq_; ++id) {
        if (is_active_[at(id)]) continue;
        double scale = 0.0;
        const double residual = slack(id, x_, scale);
        if (std::abs(residual) > options.acceptance_tolerance * scale) {
            return finish_bad_input(result);
        }
    }
    // Dual feasibility: a wrong guess shows up as a negative multiplier. Dropping one at a time
    // and recomputing ends after at most |warm_start| drops.
    for (int position = most_negative_multiplier(); position >= 0;
         position = most_negative_multiplier()) {
        drop_active(position);
        compute_point_on_active_set();
    }

    int iterations = 0;
    for (;;) {
        const int violated = most_violated_inequality(options.feasibility_tolerance);
        if (violated < 0) return finish(QpStatus::Optimal, true, x_, iterations, result);
        // Multiplier the violated constraint has accumulated over partial steps.
        double entering_multiplier = 0.0;
        for (;;) {
            if (iterations >= options.max_iterations) {
                return finish_at_cap(options, feasible_fallback, iterations, result);
            }
            ++iterations;
            project_normal(violated);
            const bool dependent = projection_is_dependent(options.dependence_tolerance);
            solve_dual_direction();
            double partial_step = kInfinity;
            const int blocking = find_blocking_constraint(partial_step);
            if (dependent) {
                // No primal direction: only dual mass can move onto the new constraint. If no
                // active inequality can give way, the constraints are inconsistent.
                if (blocking < 0) {
                    return finish(QpStatus::Infeasible, false, x_, iterations, result);
                }
                take_dual_step(partial_step);
                entering_multiplier += partial_step;
                drop_active(blocking);
                continue;
            }
            compute_primal_direction();
            double scale = 0.0;
            const double violation = slack(violated, x_, scale);
            const double curvature = projection_.tail(n - num_active_).squaredNorm();
            const double full_step = std::max(0.0, -violation / curvature);
            const double step = std::min(full_step, partial_step);
            x_ += step * primal_step_;
            take_dual_step(step);
            entering_multiplier += step;
            if (full_step <= partial_step) {
                add_active(violated, entering_multiplier);
                break;
            }
            drop_active(blocking);
        }
    }
}

template <int MaxVars, int MaxEq, int MaxIneq>
double DenseQp<MaxVars, MaxEq, MaxIneq>::slack(int id, const Vector& point, double& scale) const {
    double value = -bounds_(id);
    scale = std::abs(bounds_(id));
    for (int k = 0; k < num_vars_; ++k) {
        const double term = normals_(k, id) * point(k);
        value += term;
        scale += std::abs(term);
    }
    return value;
}

template <int MaxVars, int MaxEq, int MaxIneq>
int DenseQp<MaxVars, MaxEq, MaxIneq>::most_violated_inequality(double tolerance) const {
    using namespace dense_qp_detail;
    int worst = -1;
    double worst_distance = 0.0;  // violation / |n|: distance outside the constraint's halfspace
    for (int id = num_eq_; id < num_eq_ + num_ineq_; ++id) {
        if (is_active_[at(id)]) continue;
        double scale = 0.0;
        const double value = slack(id, x_, scale);
        if (!(value < -tolerance * scale)) continue;
        const double norm = normal_norms_(id);
        const double distance = norm > 0.0 ? -value / norm : kInfinity;
        if (worst < 0 || distance > worst_distance) {
            worst = id;
            worst_distance = distance;
        }
    }
    return worst;
}

template <int MaxVars, int MaxEq, int MaxIneq>
int DenseQp<MaxVars, MaxEq, MaxIneq>::most_negative_multiplier() const {
    int position = -1;
    double lowest = 0.0;
    for (int k = 0; k < num_active_; ++k) {
        if (is_equality(active_ids_[dense_qp_detail::at(k)])) continue;
        if (multipliers_(k) < lowest) {
            lowest = multipliers_(k);
            position = k;
        }
    }
    return position;
}

template <int MaxVars, int MaxEq, int MaxIneq>
bool DenseQp<MaxVars, MaxEq, MaxIneq>::point_is_feasible(const Vector& point,
                                                         double tolerance) const {
    for (int id = 0; id < num_eq_ + num_ineq_; ++id) {
        double scale = 0.0;
        const double value = slack(id, point, scale);
        const double allowed = tolerance * scale;
        if (value < -allowed || (is_equality(id) && value > allowed)) return false;
    }
    return true;
}

template <int MaxVars, int MaxEq, int MaxIneq>
double DenseQp<MaxVars, MaxEq, MaxIneq>::largest_feasible_fraction(const Vector& from,
                                                                   const Vector& to) const {
    // Both points satisfy A x = b, so only inequalities limit the segment from -> to.
    double fraction = 1.0;
    for (int id = num_eq_; id < num_eq_ + num_ineq_; ++id) {
        double scale = 0.0;
        const double start = std::max(0.0, slack(id, from, scale));
        double rate = 0.0;
        for (int k = 0; k < num_vars_; ++k) rate += normals_(k, id) * (to(k) - from(k));
        if (rate < 0.0) fraction = std::min(fraction, start / -rate);
    }
    return fraction;
}

template <int MaxVars, int MaxEq, int MaxIneq>
QpStatus DenseQp<MaxVars, MaxEq, MaxIneq>::finish(QpStatus status, bool point_is_usable,
                                                  const Vector& point, int iterations,
                                                  Result& result) {
    const int n = num_vars_;
    result.status = status;
    result.has_feasible_point = point_is_usable;
    result.iterations = iterations;
    if (point_is_usable) {
        result.x = point;
    } else {
        result.x.setZero(n);
    }
    result.eq_multipliers.setZero(num_eq_);
    result.ineq_multipliers.setZero(num_ineq_);
    result.active_set.clear();
    for (int k = 0; k < num_active_; ++k) {
        const int id = active_ids_[dense_qp_detail::at(k)];
        if (is_equality(id)) {
            result.eq_multipliers(id) = multipliers_(k);
        } else {
            result.ineq_multipliers(id - num_eq_) = multipliers_(k);
            result.active_set.push(id - num_eq_);
        }
    }
    result.objective = objective_value(hessian_, linear_, result.x);
    result.kkt = compute_kkt_report(
        hessian_, linear_, -normals_.leftCols(num_eq_).transpose(), -bounds_.head(num_eq_),
        -normals_.rightCols(num_ineq_).transpose(), -bounds_.tail(num_ineq_), result.x,
        result.eq_multipliers, result.ineq_multipliers);
    return status;
}

template <int MaxVars, int MaxEq, int MaxIneq>
QpStatus DenseQp<MaxVars, MaxEq, MaxIneq>::finish_at_cap(const QpOptions& options,
                                                         const Vector* feasible_fallback,
                                                         int iterations, Result& result) {
    // Never hand out a raw infeasible iterate: either it is feasible already, or walk from the
    // caller's feasible point towards it as far as all constraints allow (convexity keeps that
    // segment feasible), or report that no usable point exists.
    const double tolerance = options.acceptance_tolerance;
    if (point_is_feasible(x_, tolerance)) {
        return finish(QpStatus::IterationLimit, true, x_, iterations, result);
    }
    const bool fallback_usable =
        feasible_fallback != nullptr && feasible_fallback->size() == num_vars_ &&
        feasible_fallback->allFinite() && point_is_feasible(*feasible_fallback, tolerance);
    if (!fallback_usable) return finish(QpStatus::IterationLimit, false, x_, iterations, result);
    const double fraction = largest_feasible_fraction(*feasible_fallback, x_);
    blended_ = *feasible_fallback + fraction * (x_ - *feasible_fallback);
    return finish(QpStatus::IterationLimit, true, blended_, iterations, result);
}

template <int MaxVars, int MaxEq, int MaxIneq>
QpStatus DenseQp<MaxVars, MaxEq, MaxIneq>::finish_bad_input(Result& result) {
    result = Result{};
    result.status = QpStatus::BadInput;
    if (factored_) result.x.setZero(num_vars_);
    return QpStatus::BadInput;
}

}  // namespace kestrel::qp
