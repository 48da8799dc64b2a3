// The prediction parameters, taken from the run-time parameter set and checked once.
#pragma once

#include <cstddef>

#include "base/status.hpp"
#include "params/params.hpp"

namespace kestrel::predict {

// Fewer observations than this never make a fit: the regularized problem needs two distinct
// times to be strictly convex, and three make a curve worth extrapolating.
inline constexpr std::size_t kMinObservations = 3;
// Upper bound on any board's observation window; sizes the fitting matrices of every method.
inline constexpr std::size_t kMaxWindow = 128;

struct PredictorConfig {
    int degree = 5;
    std::size_t window = 30;
    double time_weight = 1.2;
    double regularizer_weight = 15.0;
    // Kestrel's addition (0 = the paper): w_v * L * integral_{t_L}^{t_p} |B'|^2 pulls the
    // extrapolated speed towards zero, i.e. shrinks the forecast where the future heading is
    // unknown.
    double future_speed_weight = 0.0;
    double horizon_s = 2.5;
    double max_speed = 5.0;
    double max_accel = 5.0;
    bool pin_latest = false;
    int qp_max_iterations = 60;
    double outlier_speed = 12.0;
    double outlier_margin_m = 3.0;
    int outlier_reset_count = 5;
    double max_gap_s = 1.0;
    double kf_accel_noise = 4.0;
    double kf_meas_sigma_m = 0.3;

    static PredictorConfig from_params(const Params& params);
    // kInvalidArgument when a value is out of its domain or the window exceeds `capacity`.
    Status validate(std::size_t capacity) const;
};

}  // namespace kestrel::predict
