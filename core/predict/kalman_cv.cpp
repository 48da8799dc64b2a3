#include "predict/kalman_cv.hpp"

namespace kestrel::predict {

void ConstantVelocityKalman::initialize(const TargetObservation& first,
                                        const PredictorConfig& config) {
    state_.row(0) = first.position.transpose();
    state_.row(1).setZero();
    const double sigma = config.kf_meas_sigma_m;
    covariance_ << sigma * sigma, 0.0, 0.0, config.max_speed * config.max_speed;
    last_stamp_ = first.stamp;
    initialized_ = true;
}

void ConstantVelocityKalman::step(const TargetObservation& observation,
                                  const PredictorConfig& config) {
    const double dt = (observation.stamp - last_stamp_).seconds();
    Eigen::Matrix2d transition;
    transition << 1.0, dt, 0.0, 1.0;
    const double q = config.kf_accel_noise;
    Eigen::Matrix2d process;
    process << q * dt * dt * dt / 3.0, q * dt * dt / 2.0, q * dt * dt / 2.0, q * dt;
    state_ = transition * state_;
    covariance_ = transition * covariance_ * transition.transpose() + process;

    const double r = config.kf_meas_sigma_m * config.kf_meas_sigma_m;
    const double innovation_variance = covariance_(0, 0) + r;
    const Eigen::Vector2d gain = covariance_.col(0) / innovation_variance;
    const Eigen::RowVector3d innovation = observation.position.transpose() - state_.row(0);
    state_ += gain * innovation;
    // Joseph form: stays symmetric positive definite under rounding.
    Eigen::Matrix2d i_kh = Eigen::Matrix2d::Identity();
    i_kh.col(0) -= gain;
    covariance_ = i_kh * covariance_ * i_kh.transpose() + r * gain * gain.transpose();
    last_stamp_ = observation.stamp;
}

FitReport ConstantVelocityKalman::fit(const IVector<TargetObservation>& window,
                                      const PredictorConfig& config, TargetPrediction& out) {
    // The window may have been trimmed or restarted since the last call: start over when the
    // filter's newest input is no longer in it.
    if (initialized_ && (window.front().stamp > last_stamp_ || window.back().stamp < last_stamp_)) {
        initialized_ = false;
    }
    for (const TargetObservation& o : window) {
        if (!initialized_) {
            initialize(o, config);
        } else if (o.stamp > last_stamp_) {
            step(o, config);
        }
    }
    TargetPrediction::Coefficients coefficients = TargetPrediction::Coefficients::Zero();
    coefficients.topRows(2) = state_;
    out.set(last_stamp_, 1, coefficients, window.front().stamp,
            last_stamp_ + Duration::from_seconds(config.horizon_s), PredictionQuality::kGood);
    FitReport report;
    report.outcome = FitOutcome::kOptimal;
    return report;
}

}  // namespace kestrel::predict
