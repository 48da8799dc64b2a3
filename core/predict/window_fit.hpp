// Pieces shared by the regression methods: times of the window relative to its newest
// observation, and positions relative to the newest observed position (both keep the fitting
// problems well scaled wherever and whenever the vehicle flies).
#pragma once

#include <Eigen/Core>

#include "base/static_vector.hpp"
#include "predict/observation.hpp"
#include "predict/prediction.hpp"
#include "predict/predictor_config.hpp"

namespace kestrel::predict {

struct CenteredWindow {
    int count = 0;
    Eigen::Matrix<double, Eigen::Dynamic, 1, 0, static_cast<int>(kMaxWindow), 1> dt;  // <= 0
    Eigen::Matrix<double, Eigen::Dynamic, 3, 0, static_cast<int>(kMaxWindow), 3> offset;
    Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // newest position
    Timestamp newest;
    Timestamp oldest;
};

void center_window(const IVector<TargetObservation>& window, CenteredWindow& out);

// Publishes coefficients of a polynomial in dt = t - newest (positions relative to the origin)
// as a prediction valid from the oldest observation to newest + horizon.
void publish_polynomial(const CenteredWindow& window, int degree,
                        const TargetPrediction::Coefficients& centered, double horizon_s,
                        PredictionQuality quality, TargetPrediction& out);

}  // namespace kestrel::predict
