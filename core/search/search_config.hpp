// The kinodynamic and grid search parameters, taken from the run-time parameter set and
// checked once. Defaults equal the schema's (params_search.hpp).
#pragma once

#include "base/status.hpp"
#include "params/params.hpp"

namespace kestrel::search {

struct SearchConfig {
    double max_speed = 4.5;   // v_max
    double max_accel = 5.0;   // a_max (norm)
    double axis_accel = 0.0;  // a_mt per axis; 0 means a_max / sqrt(3)
    int input_levels = 2;     // n_a
    int duration_steps = 4;   // n_t
    double max_duration_s = 0.3;
    double time_weight = 1.0;        // rho
    double horizon_weight = 1000.0;  // K_t
    double horizon_s = 1.5;          // S_t
    double goal_blend = 0.5;         // phi
    double heuristic_weight = 10.0;  // lambda_heu (no tie-breaker factor: ties go by index)
    double goal_motion = 0.0;        // share of the goal's velocity it keeps in D (0: the paper)
    double goal_radius_m = 0.5;
    double voxel_m = 0.1;
    double velocity_bin_mps = 0.0;
    int max_expansions = 120;
    double check_step_m = 0.1;
    double analytic_max_s = 3.0;
    double escape_radius_m = 1.0;

    static SearchConfig from_params(const Params& params);
    // kInvalidArgument for values out of their domain or a horizon too deep for the path.
    Status validate() const;

    double effective_axis_accel() const;
    // dT_m / n_t: every primitive lasts a whole number of these.
    double tick_s() const { return max_duration_s / duration_steps; }
};

struct GridSearchConfig {
    int max_expansions = 20000;

    static GridSearchConfig from_params(const Params& params);
    Status validate() const;
};

}  // namespace kestrel::search
