#include "predict/polynomial_regression.hpp"

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <cmath>

#include "math/polynomial_gram.hpp"
#include "predict/window_fit.hpp"

namespace kestrel::predict {

namespace {

constexpr int kMaxCoefficients = TargetPrediction::kMaxDegree + 1;
constexpr int kMaxRows = static_cast<int>(kMaxWindow) + kMaxCoefficients;
using StackedMatrix =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxRows, kMaxCoefficients>;
using StackedRhs = Eigen::Matrix<double, Eigen::Dynamic, 3, 0, kMaxRows, 3>;
using Square =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxCoefficients, kMaxCoefficients>;

}  // namespace

FitReport PolynomialRegression::fit(const IVector<TargetObservation>& window,
                                    const PredictorConfig& config, TargetPrediction& out) {
    FitReport report;
    CenteredWindow centered;
    center_window(window, centered);
    const int n = config.degree;
    const int cols = n + 1;
    const int m = centered.count;

    // Regularizer rows: R with R'R = lambda * m * G, G the Gram matrix of p'' over [t_1, t_p].
    // G is only semi-definite (constants and lines cost nothing), so its square root comes from
    // a pivoted LDL' with tiny negative pivots (rounding) clamped to zero.
    math::BoundedMatrix gram;
    if (math::monomial_gram_matrix(n, 0.0, centered.dt(0), config.horizon_s, 2, &gram) !=
        math::MathStatus::kOk) {
        return report;
    }
    const Square scaled_gram = gram * (config.regularizer_weight * static_cast<double>(m));
    const Eigen::LDLT<Square> ldlt(scaled_gram);
    if (ldlt.info() != Eigen::Success) return report;
    Square root = Square::Zero(cols, cols);
    const auto& vector_d = ldlt.vectorD();
    Square lower = ldlt.matrixL();
    for (int i = 0; i < cols; ++i) {
        root.row(i) = std::sqrt(vector_d(i) > 0.0 ? vector_d(i) : 0.0) * lower.col(i).transpose();
    }
    // root currently holds D^1/2 L' in the permuted order; undo the permutation on the columns.
    const Square unpermuted = root * ldlt.transpositionsP();

    StackedMatrix a(m + cols, cols);
    StackedRhs rhs(m + cols, 3);
    math::BasisRow row;
    for (int i = 0; i < m; ++i) {
        (void)math::monomial_basis_row(n, 0.0, centered.dt(i), 0, &row);
        a.row(i) = row;
        rhs.row(i) = centered.offset.row(i);
    }
    a.bottomRows(cols) = unpermuted;
    rhs.bottomRows(cols).setZero();

    const Eigen::HouseholderQR<StackedMatrix> qr(a);
    const Eigen::Matrix<double, Eigen::Dynamic, 3, 0, kMaxCoefficients, 3> solution = qr.solve(rhs);
    if (!solution.allFinite()) return report;

    TargetPrediction::Coefficients coefficients = TargetPrediction::Coefficients::Zero();
    coefficients.topRows(cols) = solution;
    publish_polynomial(centered, n, coefficients, config.horizon_s, PredictionQuality::kGood, out);
    report.outcome = FitOutcome::kOptimal;
    return report;
}

}  // namespace kestrel::predict
