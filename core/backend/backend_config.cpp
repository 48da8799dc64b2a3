#include "backend/backend_config.hpp"

#include <cmath>

namespace kestrel::backend {

BackendConfig BackendConfig::from_params(const Params& params) {
    BackendConfig c;
    c.max_speed = params.backend_max_speed;
    c.max_accel = params.backend_max_accel;
    c.time_weight = params.backend_time_weight;
    c.barrier_weight = params.backend_barrier_weight;
    c.speed_penalty_weight = params.backend_speed_penalty_weight;
    c.accel_penalty_weight = params.backend_accel_penalty_weight;
    c.penalty_limit_scale = params.backend_penalty_limit_scale;
    c.path_guess = params.backend_path_guess;
    c.corridor_penalty_weight = params.backend_corridor_penalty_weight;
    c.corridor_margin_m = params.backend_corridor_margin_m;
    c.samples_per_piece = params.backend_samples_per_piece;
    c.initial_speed_fraction = params.backend_initial_speed_fraction;
    c.max_iterations = params.backend_max_iterations;
    c.max_evaluations = params.backend_max_evaluations;
    c.max_call_evaluations = params.backend_max_call_evaluations;
    c.line_search_trials = params.backend_line_search_trials;
    c.max_step = params.backend_max_step;
    c.gradient_tolerance = params.backend_gradient_tolerance;
    c.decrease_tolerance = params.backend_decrease_tolerance;
    c.split_rounds = params.backend_split_rounds;
    c.recovery_attempts = params.backend_recovery_attempts;
    c.recovery_penalty_gain = params.backend_recovery_penalty_gain;
    c.sample_step_s = params.backend_sample_step_s;
    c.max_samples = params.backend_max_samples;
    c.speed_tolerance = params.backend_speed_tolerance;
    c.accel_tolerance = params.backend_accel_tolerance;
    c.corridor_tolerance_m = params.backend_corridor_tolerance_m;
    c.boundary_tolerance = params.backend_boundary_tolerance;
    return c;
}

Status BackendConfig::validate() const {
    const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
    const auto non_negative = [](double v) { return std::isfinite(v) && v >= 0.0; };
    const bool ok =
        positive(max_speed) && positive(max_accel) && non_negative(time_weight) &&
        positive(barrier_weight) && non_negative(speed_penalty_weight) &&
        non_negative(accel_penalty_weight) && positive(penalty_limit_scale) &&
        penalty_limit_scale <= 1.0 && non_negative(corridor_penalty_weight) &&
        non_negative(corridor_margin_m) && samples_per_piece >= 1 &&
        positive(initial_speed_fraction) && initial_speed_fraction <= 1.0 && max_iterations >= 1 &&
        max_evaluations >= 1 && max_call_evaluations >= 1 && line_search_trials >= 1 &&
        positive(max_step) && non_negative(gradient_tolerance) &&
        non_negative(decrease_tolerance) && split_rounds >= 0 && recovery_attempts >= 0 &&
        positive(recovery_penalty_gain) && positive(sample_step_s) && sample_step_s <= 0.01 &&
        max_samples >= 2 && non_negative(speed_tolerance) && non_negative(accel_tolerance) &&
        non_negative(corridor_tolerance_m) && non_negative(boundary_tolerance);
    return ok ? Status::kOk : Status::kInvalidArgument;
}

optim::LbfgsConfig BackendConfig::lbfgs() const {
    optim::LbfgsConfig c;
    c.max_iterations = max_iterations;
    c.max_evaluations = max_evaluations;
    c.max_line_search_trials = line_search_trials;
    c.gradient_tolerance = gradient_tolerance;
    c.decrease_tolerance = decrease_tolerance;
    c.max_step = max_step;
    return c;
}

}  // namespace kestrel::backend
