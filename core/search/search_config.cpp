#include "search/search_config.hpp"

#include <cmath>

#include "search/search_types.hpp"

namespace kestrel::search {

SearchConfig SearchConfig::from_params(const Params& params) {
    SearchConfig c;
    c.max_speed = params.search_max_speed;
    c.max_accel = params.search_max_accel;
    c.axis_accel = params.search_axis_accel;
    c.input_levels = params.search_input_levels;
    c.duration_steps = params.search_duration_steps;
    c.max_duration_s = params.search_max_duration_s;
    c.time_weight = params.search_time_weight;
    c.horizon_weight = params.search_horizon_weight;
    c.horizon_s = params.search_horizon_s;
    c.goal_blend = params.search_goal_blend;
    c.heuristic_weight = params.search_heuristic_weight;
    c.goal_motion = params.search_goal_motion;
    c.goal_radius_m = params.search_goal_radius_m;
    c.voxel_m = params.search_voxel_m;
    c.velocity_bin_mps = params.search_velocity_bin_mps;
    c.max_expansions = params.search_max_expansions;
    c.check_step_m = params.search_check_step_m;
    c.analytic_max_s = params.search_analytic_max_s;
    c.escape_radius_m = params.search_escape_radius_m;
    return c;
}

double SearchConfig::effective_axis_accel() const {
    return axis_accel > 0.0 ? axis_accel : max_accel / std::sqrt(3.0);
}

Status SearchConfig::validate() const {
    const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
    const auto non_negative = [](double v) { return std::isfinite(v) && v >= 0.0; };
    bool ok = positive(max_speed) && positive(max_accel) && non_negative(axis_accel) &&
              input_levels >= 1 && input_levels <= 4 && duration_steps >= 1 &&
              duration_steps <= 8 && positive(max_duration_s) && positive(time_weight) &&
              non_negative(horizon_weight) && positive(horizon_s) && goal_blend >= 0.0 &&
              goal_blend <= 1.0 && non_negative(heuristic_weight) && goal_motion >= 0.0 &&
              goal_motion <= 1.0 && positive(goal_radius_m) && positive(voxel_m) &&
              non_negative(velocity_bin_mps) && max_expansions >= 1 && positive(check_step_m) &&
              positive(analytic_max_s) && non_negative(escape_radius_m);
    if (!ok) return Status::kInvalidArgument;
    // Nodes deeper than S_t are never expanded, so a path has at most S_t / tick + n_t
    // primitives, plus one analytic segment.
    const double depth = std::ceil(horizon_s / tick_s()) + duration_steps + 1;
    if (depth > static_cast<double>(kMaxPathSegments)) return Status::kInvalidArgument;
    // Voxel indices are packed in 16 bits per axis (see the visited hash).
    if (voxel_m < 0.01) return Status::kInvalidArgument;
    return Status::kOk;
}

GridSearchConfig GridSearchConfig::from_params(const Params& params) {
    GridSearchConfig c;
    c.max_expansions = params.search_grid_max_expansions;
    return c;
}

Status GridSearchConfig::validate() const {
    return max_expansions >= 1 ? Status::kOk : Status::kInvalidArgument;
}

}  // namespace kestrel::search
