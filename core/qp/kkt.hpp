#pragma once

// KKT residuals and objective of any candidate solution, for tests, logs and the solver itself.
// Works on any Eigen dense expressions and allocates nothing: every quantity is accumulated
// row by row instead of forming temporaries.

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "qp/qp_types.hpp"

namespace kestrel::qp {

namespace kkt_detail {

// Induced infinity norm (largest absolute row sum); 0 for an empty matrix.
template <typename Derived>
double matrix_inf_norm(const Eigen::MatrixBase<Derived>& m) {
    double norm = 0.0;
    for (Eigen::Index i = 0; i < m.rows(); ++i) norm = std::max(norm, m.row(i).cwiseAbs().sum());
    return norm;
}

template <typename Derived>
double vector_inf_norm(const Eigen::MatrixBase<Derived>& v) {
    return v.size() == 0 ? 0.0 : v.cwiseAbs().maxCoeff();
}

}  // namespace kkt_detail

// 1/2 x'Hx + f'x. Arguments: square H, column vectors f and x of matching size.
template <typename DH, typename DF, typename DX>
double objective_value(const Eigen::MatrixBase<DH>& hessian, const Eigen::MatrixBase<DF>& linear,
                       const Eigen::MatrixBase<DX>& x) {
    double value = 0.0;
    for (Eigen::Index i = 0; i < x.size(); ++i) {
        value += x(i) * (0.5 * hessian.row(i).dot(x.transpose()) + linear(i));
    }
    return value;
}

// Residuals of (x, lambda, mu) for min 1/2 x'Hx + f'x s.t. A x = b, C x <= d; see KktReport for
// the definitions. Vectors must be column vectors; A (C) may have zero rows, and then any
// number of columns. Inconsistent sizes give a report of +inf.
template <typename DH, typename DF, typename DA, typename DB, typename DC, typename DD, typename DX,
          typename DL, typename DM>
KktReport compute_kkt_report(const Eigen::MatrixBase<DH>& hessian,
                             const Eigen::MatrixBase<DF>& linear,
                             const Eigen::MatrixBase<DA>& eq_matrix,
                             const Eigen::MatrixBase<DB>& eq_rhs,
                             const Eigen::MatrixBase<DC>& ineq_matrix,
                             const Eigen::MatrixBase<DD>& ineq_rhs, const Eigen::MatrixBase<DX>& x,
                             const Eigen::MatrixBase<DL>& eq_multipliers,
                             const Eigen::MatrixBase<DM>& ineq_multipliers) {
    using kkt_detail::matrix_inf_norm;
    using kkt_detail::vector_inf_norm;
    KktReport report;
    const Eigen::Index n = x.size();
    const Eigen::Index ne = eq_rhs.size();
    const Eigen::Index ni = ineq_rhs.size();
    const bool sizes_ok = hessian.rows() == n && hessian.cols() == n && linear.size() == n &&
                          eq_matrix.rows() == ne && (ne == 0 || eq_matrix.cols() == n) &&
                          eq_multipliers.size() == ne && ineq_matrix.rows() == ni &&
                          (ni == 0 || ineq_matrix.cols() == n) && ineq_multipliers.size() == ni;
    if (!sizes_ok) return report;

    const double norm_x = vector_inf_norm(x);
    const double norm_a = matrix_inf_norm(eq_matrix);
    const double norm_c = matrix_inf_norm(ineq_matrix);
    const double norm_lambda = vector_inf_norm(eq_multipliers);
    const double norm_mu = vector_inf_norm(ineq_multipliers);
    const double norm_d = vector_inf_norm(ineq_rhs);

    double stationarity = 0.0;
    for (Eigen::Index k = 0; k < n; ++k) {
        double gradient = hessian.row(k).dot(x.transpose()) + linear(k);
        if (ne > 0) gradient += eq_matrix.col(k).dot(eq_multipliers);
        if (ni > 0) gradient += ineq_matrix.col(k).dot(ineq_multipliers);
        stationarity = std::max(stationarity, std::abs(gradient));
    }

    double feasibility = 0.0;
    for (Eigen::Index i = 0; i < ne; ++i) {
        feasibility =
            std::max(feasibility, std::abs(eq_matrix.row(i).dot(x.transpose()) - eq_rhs(i)));
    }
    double complementarity = 0.0;
    double dual_sign = 0.0;
    for (Eigen::Index i = 0; i < ni; ++i) {
        const double excess = ineq_matrix.row(i).dot(x.transpose()) - ineq_rhs(i);
        feasibility = std::max(feasibility, excess);
        complementarity = std::max(complementarity, std::abs(ineq_multipliers(i) * excess));
        dual_sign = std::max(dual_sign, -ineq_multipliers(i));
    }

    report.stationarity = stationarity;
    report.primal_feasibility = feasibility;
    report.complementarity = complementarity;
    report.dual_sign = dual_sign;
    report.relative_stationarity =
        stationarity / (matrix_inf_norm(hessian) * norm_x + vector_inf_norm(linear) +
                        norm_a * norm_lambda + norm_c * norm_mu + 1.0);
    report.relative_primal_feasibility =
        feasibility / (norm_a * norm_x + vector_inf_norm(eq_rhs) + norm_c * norm_x + norm_d + 1.0);
    report.relative_complementarity =
        complementarity / (norm_mu * (norm_c * norm_x + norm_d) + 1.0);
    report.relative_dual_sign = dual_sign / (norm_mu + 1.0);
    return report;
}

}  // namespace kestrel::qp
