// The paper's comparison method (Chen, Liu and Shen, IROS 2016): a monomial polynomial fitted
// to the window, unweighted and unconstrained, with the acceleration regularizer
// lambda * L * integral_{t_1}^{t_p} |p''|^2 (lambda is the shared w_p). Times are relative to the
// newest observation. Solved as one stacked least-squares problem by Householder QR; the normal
// equations are never formed.
#pragma once

#include "predict/prediction_method.hpp"

namespace kestrel::predict {

class PolynomialRegression final : public PredictionMethod {
  public:
    const char* name() const override { return "chen2016"; }
    FitReport fit(const IVector<TargetObservation>& window, const PredictorConfig& config,
                  TargetPrediction& out) override;
};

}  // namespace kestrel::predict
