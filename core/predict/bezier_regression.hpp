// The paper's predictor (Sect. III-A): a Bezier curve of degree n fitted to the window with weights
// w_i = tanh(k_t / (t_L - t_i)) (w_L = 1), regularized by w_p * L * integral_{t_1}^{t_p} |B''|^2,
// and extrapolated to t_p. Velocity and acceleration bounds hold on the hodograph control points,
// scaled by n/S and n(n-1)/S^2 for the curve's time span S (the paper's printed velocity bound
// drops the 1/S). The three axes share the Hessian and the constraint matrix, so the QP is factored
// once per fit and solved three times, warm-started from the previous fit.
#pragma once

#include <array>

#include "predict/prediction_method.hpp"
#include "qp/dense_qp.hpp"

namespace kestrel::predict {

class BezierRegression final : public PredictionMethod {
  public:
    static constexpr int kMaxVars = TargetPrediction::kMaxDegree + 1;
    // Two-sided bounds on n velocity and n - 1 acceleration control points.
    static constexpr int kMaxInequalities =
        2 * TargetPrediction::kMaxDegree + 2 * (TargetPrediction::kMaxDegree - 1);
    using Qp = qp::DenseQp<kMaxVars, 1, kMaxInequalities>;

    // `name` labels the variant in benchmarks and logs (e.g. "bezier", "bezier_pinned").
    explicit BezierRegression(const char* name = "bezier") : name_(name) {}

    const char* name() const override { return name_; }
    FitReport fit(const IVector<TargetObservation>& window, const PredictorConfig& config,
                  TargetPrediction& out) override;
    void reset() override {
        for (auto& set : warm_start_) set.clear();
    }

    // The solver's answer for each axis in the newest fit (for tests and logs).
    const Qp::Result& axis_result(int axis) const {
        return results_[static_cast<std::size_t>(axis)];
    }

  private:
    const char* name_;
    Qp qp_;
    std::array<Qp::Result, 3> results_{};
    std::array<Qp::ActiveSet, 3> warm_start_{};
};

}  // namespace kestrel::predict
