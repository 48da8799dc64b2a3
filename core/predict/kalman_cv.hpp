// Baseline: a constant-velocity Kalman filter per axis (white-acceleration process noise). The
// axes share one dynamic model and one noise level, so they share one 2x2 covariance. Its
// prediction is the straight line from the filtered position along the filtered velocity.
#pragma once

#include <Eigen/Core>

#include "predict/prediction_method.hpp"

namespace kestrel::predict {

class ConstantVelocityKalman final : public PredictionMethod {
  public:
    const char* name() const override { return "kf_cv"; }
    FitReport fit(const IVector<TargetObservation>& window, const PredictorConfig& config,
                  TargetPrediction& out) override;
    void reset() override { initialized_ = false; }

  private:
    void initialize(const TargetObservation& first, const PredictorConfig& config);
    void step(const TargetObservation& observation, const PredictorConfig& config);

    bool initialized_ = false;
    Timestamp last_stamp_;
    Eigen::Matrix<double, 2, 3> state_ = Eigen::Matrix<double, 2, 3>::Zero();  // rows: p, v
    Eigen::Matrix2d covariance_ = Eigen::Matrix2d::Identity();
};

}  // namespace kestrel::predict
