// predict::TargetPrediction as the search's TargetFuture: tau seconds after `now`, clamped to
// the prediction's validity window (beyond it the polynomial would extrapolate freely).
#pragma once

#include "base/time.hpp"
#include "predict/prediction.hpp"
#include "search/search_types.hpp"

namespace kestrel::search {

class PredictionFuture : public TargetFuture {
  public:
    PredictionFuture(const predict::TargetPrediction& prediction, Timestamp now)
        : prediction_(prediction), now_(now) {}

    Eigen::Vector3d position_at(double tau) const override;
    Eigen::Vector3d velocity_at(double tau) const override;

  private:
    double offset(double tau) const;  // seconds after the prediction's reference

    const predict::TargetPrediction& prediction_;
    Timestamp now_;
};

}  // namespace kestrel::search
