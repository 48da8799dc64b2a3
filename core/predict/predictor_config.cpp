#include "predict/predictor_config.hpp"

#include <cmath>

#include "predict/prediction.hpp"

namespace kestrel::predict {

PredictorConfig PredictorConfig::from_params(const Params& params) {
    PredictorConfig c;
    c.degree = params.predict_degree;
    c.window = static_cast<std::size_t>(params.predict_window);
    c.time_weight = params.predict_time_weight;
    c.regularizer_weight = params.predict_regularizer_weight;
    c.future_speed_weight = params.predict_future_speed_weight;
    c.horizon_s = params.predict_horizon_s;
    c.max_speed = params.predict_max_speed;
    c.max_accel = params.predict_max_accel;
    c.pin_latest = params.predict_pin_latest;
    c.qp_max_iterations = params.predict_qp_max_iterations;
    c.outlier_speed = params.predict_outlier_speed;
    c.outlier_margin_m = params.predict_outlier_margin_m;
    c.outlier_reset_count = params.predict_outlier_reset_count;
    c.max_gap_s = params.predict_max_gap_s;
    c.kf_accel_noise = params.predict_kf_accel_noise;
    c.kf_meas_sigma_m = params.predict_kf_meas_sigma_m;
    return c;
}

Status PredictorConfig::validate(std::size_t capacity) const {
    const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
    const bool ok =
        degree >= 2 && degree <= TargetPrediction::kMaxDegree && window >= kMinObservations &&
        window <= capacity && window <= kMaxWindow && std::isfinite(time_weight) &&
        time_weight >= 0.0 && std::isfinite(regularizer_weight) && regularizer_weight >= 0.0 &&
        std::isfinite(future_speed_weight) && future_speed_weight >= 0.0 && positive(horizon_s) &&
        positive(max_speed) && positive(max_accel) && qp_max_iterations >= 1 &&
        positive(outlier_speed) && std::isfinite(outlier_margin_m) && outlier_margin_m >= 0.0 &&
        outlier_reset_count >= 1 && positive(max_gap_s) && positive(kf_accel_noise) &&
        positive(kf_meas_sigma_m);
    return ok ? Status::kOk : Status::kInvalidArgument;
}

}  // namespace kestrel::predict
