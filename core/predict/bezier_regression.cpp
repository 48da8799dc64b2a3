#include "predict/bezier_regression.hpp"

#include <cmath>

#include "math/bernstein.hpp"
#include "math/polynomial_gram.hpp"
#include "predict/window_fit.hpp"

namespace kestrel::predict {

namespace {

using Hessian = qp::BoundedMatrix<BezierRegression::kMaxVars, BezierRegression::kMaxVars>;
using Vector = qp::BoundedVector<BezierRegression::kMaxVars>;
using IneqMatrix =
    qp::BoundedMatrix<BezierRegression::kMaxInequalities, BezierRegression::kMaxVars>;
using IneqVector = qp::BoundedVector<BezierRegression::kMaxInequalities>;
using EqMatrix = qp::BoundedMatrix<1, BezierRegression::kMaxVars>;
using EqVector = qp::BoundedVector<1>;

// Rows [D; -D] <= bound for derivative matrix D, appended at `row`.
void append_two_sided(const math::BoundedMatrix& d, double bound, IneqMatrix& c, IneqVector& rhs,
                      Eigen::Index& row) {
    const Eigen::Index k = d.rows();
    c.middleRows(row, k) = d;
    c.middleRows(row + k, k) = -d;
    rhs.segment(row, 2 * k).setConstant(bound);
    row += 2 * k;
}

}  // namespace

FitReport BezierRegression::fit(const IVector<TargetObservation>& window,
                                const PredictorConfig& config, TargetPrediction& out) {
    FitReport report;
    CenteredWindow centered;
    center_window(window, centered);
    const int n = config.degree;
    const int vars = n + 1;
    const int m = centered.count;
    // The curve is parametrized over the whole prediction window [t_1, t_p] (span S), not only
    // the fitted part [t_1, t_L]: the hodograph bounds then hold on everything the planner
    // reads, extrapolation included (with a curve on [t_1, t_L] they bind only up to t_L).
    const double start = centered.dt(0);  // t_1 relative to t_L (< 0)
    const double span = config.horizon_s - start;
    const double newest_s = -start / span;  // s of t_L
    // Hessian: 2 (sum_i w_i b_i b_i' + w_p m Q), Q the Gram matrix of B'' over [t_1, t_p].
    math::BoundedMatrix gram;
    if (math::bezier_gram_matrix(n, start, span, start, config.horizon_s, 2, &gram) !=
        math::MathStatus::kOk) {
        return report;
    }
    Hessian hessian = gram * (config.regularizer_weight * static_cast<double>(m));
    if (config.future_speed_weight > 0.0) {
        if (math::bezier_gram_matrix(n, start, span, 0.0, config.horizon_s, 1, &gram) !=
            math::MathStatus::kOk) {
            return report;
        }
        hessian += gram * (config.future_speed_weight * static_cast<double>(m));
    }
    Eigen::Matrix<double, Eigen::Dynamic, 3, 0, kMaxVars, 3> linear =
        Eigen::Matrix<double, Eigen::Dynamic, 3, 0, kMaxVars, 3>::Zero(vars, 3);
    math::BasisRow basis;
    for (int i = 0; i < m; ++i) {
        const double age = -centered.dt(i);
        const double weight = i == m - 1 ? 1.0 : std::tanh(config.time_weight / age);
        (void)math::bernstein_basis(n, (centered.dt(i) - start) / span, 0, &basis);
        hessian.noalias() += weight * basis.transpose() * basis;
        linear.noalias() -= weight * basis.transpose() * centered.offset.row(i);
    }
    hessian *= 2.0;
    linear *= 2.0;

    // Bounds on the hodograph control points.
    math::BoundedMatrix velocity_map;
    math::BoundedMatrix accel_map;
    if (math::bezier_derivative_matrix(n, span, 1, &velocity_map) != math::MathStatus::kOk ||
        math::bezier_derivative_matrix(n, span, 2, &accel_map) != math::MathStatus::kOk) {
        return report;
    }
    IneqMatrix c(2 * (velocity_map.rows() + accel_map.rows()), vars);
    IneqVector d(c.rows());
    Eigen::Index row = 0;
    append_two_sided(velocity_map, config.max_speed, c, d, row);
    append_two_sided(accel_map, config.max_accel, c, d, row);

    // Optional pin of the curve to the newest observation (the origin): B(t_L) = 0.
    EqMatrix a(config.pin_latest ? 1 : 0, vars);
    EqVector b(a.rows());
    if (config.pin_latest) {
        (void)math::bernstein_basis(n, newest_s, 0, &basis);
        a.row(0) = basis;
        b.setZero();
    }

    if (qp_.factor(hessian) != qp::QpStatus::Optimal) return report;
    qp::QpOptions options;
    options.max_iterations = config.qp_max_iterations;
    // Standing still at the newest observation satisfies every bound and the pin.
    const Vector standstill = Vector::Zero(vars);

    TargetPrediction::Coefficients bernstein = TargetPrediction::Coefficients::Zero();
    bool degraded = false;
    for (int axis = 0; axis < 3; ++axis) {
        const auto k = static_cast<std::size_t>(axis);
        Qp::Result& result = results_[k];
        const qp::QpStatus status =
            qp_.solve(linear.col(axis), a, b, c, d, options, result, &warm_start_[k], &standstill);
        report.solver_iterations += result.iterations;
        if (status == qp::QpStatus::IterationLimit && result.has_feasible_point) {
            degraded = true;
        } else if (status != qp::QpStatus::Optimal) {
            return report;
        }
        warm_start_[k] = result.active_set;
        bernstein.col(axis).head(vars) = result.x;
    }

    // Bernstein in s = (t - t_1) / S  ->  powers of dt = t - t_L, where s = s_L + dt / S:
    // sum_p alpha_p (s_L + dt/S)^p = sum_j [sum_{p>=j} alpha_p C(p, j) s_L^(p-j)] (dt/S)^j.
    math::BoundedMatrix to_monomial;
    (void)math::bernstein_to_monomial_matrix(n, &to_monomial);
    const Eigen::Matrix<double, Eigen::Dynamic, 3, 0, kMaxVars, 3> alpha =
        to_monomial.transpose() * bernstein.topRows(vars);
    TargetPrediction::Coefficients coefficients = TargetPrediction::Coefficients::Zero();
    double scale = 1.0;
    for (int j = 0; j <= n; ++j) {
        double power = 1.0;  // s_L^(p-j)
        for (int p = j; p <= n; ++p) {
            coefficients.row(j) += math::binomial_coefficient(p, j) * power * alpha.row(p);
            power *= newest_s;
        }
        coefficients.row(j) *= scale;
        scale /= span;
    }
    publish_polynomial(centered, n, coefficients, config.horizon_s,
                       degraded ? PredictionQuality::kDegraded : PredictionQuality::kGood, out);
    report.outcome = degraded ? FitOutcome::kDegraded : FitOutcome::kOptimal;
    return report;
}

}  // namespace kestrel::predict
