// The back-end parameters, taken from the run-time parameter set and checked once.
#pragma once

#include "base/status.hpp"
#include "optim/lbfgs_types.hpp"
#include "params/params.hpp"

namespace kestrel::backend {

struct BackendConfig {
    double max_speed = 4.5;
    double max_accel = 5.0;
    double time_weight = 1000.0;
    double barrier_weight = 1.0;
    double speed_penalty_weight = 100.0;
    double accel_penalty_weight = 100.0;
    double penalty_limit_scale = 0.9;
    double corridor_penalty_weight = 1.0e5;
    double corridor_margin_m = 0.02;
    int samples_per_piece = 8;
    bool path_guess = true;  // also start from the front end's path and timing, when given
    double initial_speed_fraction = 0.5;
    int max_iterations = 40;
    int max_evaluations = 200;
    int max_call_evaluations = 1600;  // all rounds and attempts of one call
    int line_search_trials = 12;
    double max_step = 1.0;
    double gradient_tolerance = 1.0e-5;
    double decrease_tolerance = 1.0e-6;
    int split_rounds = 3;
    int recovery_attempts = 1;
    double recovery_penalty_gain = 10.0;
    double sample_step_s = 0.01;
    int max_samples = 20000;
    double speed_tolerance = 1.0e-3;
    double accel_tolerance = 1.0e-3;
    double corridor_tolerance_m = 1.0e-6;
    double boundary_tolerance = 1.0e-6;

    static BackendConfig from_params(const Params& params);
    // kInvalidArgument when a value is outside its domain.
    Status validate() const;
    // The L-BFGS settings of one optimization round.
    optim::LbfgsConfig lbfgs() const;
};

}  // namespace kestrel::backend
