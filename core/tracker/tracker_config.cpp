#include "tracker/tracker_config.hpp"

#include <algorithm>

namespace kestrel::tracker {

TrackerConfig TrackerConfig::from_params(const Params& params) {
    TrackerConfig c;
    c.takeoff_height_m = params.tracker_takeoff_height_m;
    c.replan_latency_s = params.tracker_replan_latency_s;
    c.relocate_timeout_s = params.tracker_relocate_timeout_s;
    c.hold_timeout_s = params.tracker_hold_timeout_s;
    c.standoff_distance_m = params.tracker_standoff_distance_m;
    c.standoff_height_m = params.tracker_standoff_height_m;
    c.goal_lead_s = params.tracker_goal_lead_s;
    c.min_target_distance_m = params.tracker_min_target_distance_m;
    c.fence =
        Eigen::AlignedBox3d(Eigen::Vector3d(params.tracker_fence_min_x, params.tracker_fence_min_y,
                                            params.tracker_min_altitude_m),
                            Eigen::Vector3d(params.tracker_fence_max_x, params.tracker_fence_max_y,
                                            params.tracker_max_altitude_m));
    c.yaw_mode = params.tracker_yaw_mode == 1 ? YawMode::kFaceTarget : YawMode::kAlongTrajectory;
    c.yaw_rate_max = params.tracker_yaw_rate_max;
    c.yaw_accel_max = params.tracker_yaw_accel_max;
    c.yaw_along_speed = params.tracker_yaw_along_speed;
    c.yaw_target_keep_rad = params.tracker_yaw_target_keep_rad;
    c.yaw_max_off_path_rad = params.tracker_yaw_max_off_path_rad;
    c.brake_accel = params.tracker_brake_accel;
    c.safe_stop_points = params.tracker_safe_stop_points;
    c.unknown_near_stop = params.tracker_unknown_near_stop;
    c.safety_step_s = params.tracker_safety_step_s;
    c.safety_max_samples = params.tracker_safety_max_samples;
    c.min_remaining_s = params.tracker_min_remaining_s;
    c.detection_max_age_s = params.tracker_detection_max_age_s;
    c.pose_extrapolation_s = params.tracker_pose_extrapolation_s;
    c.relocate_horizon_s = params.tracker_relocate_horizon_s;
    c.relocate_end_at_rest = params.tracker_relocate_end_at_rest;
    c.relocate_speed = params.tracker_relocate_speed;
    c.guide_distance_m = params.tracker_guide_distance_m;
    c.guide_stuck_radius_m = params.tracker_guide_stuck_radius_m;
    c.guide_stuck_s = params.tracker_guide_stuck_s;
    c.guide_lookahead_m = params.tracker_guide_lookahead_m;
    c.guide_max_expansions = params.tracker_guide_max_expansions;
    c.link_loss_land_s = params.tracker_link_loss_land_s;
    c.low_battery = params.tracker_low_battery;
    c.arrive_tolerance_m = params.tracker_arrive_tolerance_m;
    c.predictor = predict::PredictorConfig::from_params(params);
    c.map = map::MapConfig::from_params(params);
    c.search = search::SearchConfig::from_params(params);
    c.grid = search::GridSearchConfig::from_params(params);
    c.corridor = corridor::CorridorConfig::from_params(params);
    c.backend = backend::BackendConfig::from_params(params);
    return c;
}

Status TrackerConfig::validate() const {
    if (!(fence.min().array() < fence.max().array()).all()) return Status::kInvalidArgument;
    if (!(relocate_timeout_s < hold_timeout_s)) return Status::kInvalidArgument;
    // The stand-off point itself must not be nearer the target than plans may come.
    if (standoff_distance_m < min_target_distance_m) return Status::kInvalidArgument;
    // A vehicle holding the stand-off must not count as stuck far from the person.
    if (guide_distance_m > 0.0 && !(guide_distance_m > standoff_distance_m))
        return Status::kInvalidArgument;
    if (backend.max_speed > search.max_speed + 1.0e-9 ||
        backend.max_accel > search.max_accel + 1.0e-9) {
        return Status::kInvalidArgument;
    }
    if (!(brake_accel <= backend.max_accel)) return Status::kInvalidArgument;
    if (search.validate() != Status::kOk || grid.validate() != Status::kOk ||
        corridor.validate() != Status::kOk || backend.validate() != Status::kOk) {
        return Status::kInvalidArgument;
    }
    return Status::kOk;
}

BrakeConfig TrackerConfig::brakes() const {
    BrakeConfig brake;
    brake.brake_accel = brake_accel;
    brake.max_accel = backend.max_accel;
    return brake;
}

double TrackerConfig::top_speed() const { return std::max(search.max_speed, backend.max_speed); }

double TrackerConfig::unknown_near_radius(double speed) const {
    if (!unknown_near_stop) return map.unknown_near_radius;
    // The gentle brake (braking.cpp) decelerates over 1.5 v / a and covers half of v times that.
    // (Sized by the hardest brake instead, it measured worse: docs/benchmarks.md, session 18.)
    // Above the fastest a plan flies (a gust, an estimator's jump) no plan validates anyway;
    // the cap bounds the near-unknown layer's work at its measured worst case (timing budget).
    speed = std::min(speed, top_speed());
    const double stop = 0.75 * speed * speed / brake_accel;
    return std::max(map.unknown_near_radius,
                    stop + speed * replan_latency_s + map.unknown_inflation_radius);
}

}  // namespace kestrel::tracker
