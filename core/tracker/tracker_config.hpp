// The tracking manager's parameters (params_tracker.hpp), checked once. Defaults equal the
// schema's. The planners' own configurations travel with it so one object configures a cycle.
#pragma once

#include <Eigen/Geometry>

#include "backend/backend_config.hpp"
#include "base/status.hpp"
#include "corridor/corridor.hpp"
#include "map/map_config.hpp"
#include "params/params.hpp"
#include "predict/predictor_config.hpp"
#include "search/search_config.hpp"
#include "tracker/braking.hpp"

namespace kestrel::tracker {

enum class YawMode : std::uint8_t { kAlongTrajectory, kFaceTarget };

struct TrackerConfig {
    double takeoff_height_m = 1.5;
    double replan_latency_s = 0.05;
    double relocate_timeout_s = 0.4;
    double hold_timeout_s = 4.0;
    double standoff_distance_m = 1.2;
    double standoff_height_m = 0.4;
    double goal_lead_s = 0.0;
    double min_target_distance_m = 0.8;
    Eigen::AlignedBox3d fence{Eigen::Vector3d(-100.0, -100.0, 0.5),
                              Eigen::Vector3d(100.0, 100.0, 2.6)};
    YawMode yaw_mode = YawMode::kAlongTrajectory;
    double yaw_rate_max = 2.0;
    double yaw_accel_max = 6.0;
    double yaw_along_speed = 0.8;
    double yaw_target_keep_rad = 1.3;
    double yaw_max_off_path_rad = 0.5;
    double brake_accel = 3.5;
    int safe_stop_points = 0;
    bool unknown_near_stop = false;
    double safety_step_s = 0.01;
    int safety_max_samples = 800;
    double min_remaining_s = 0.4;
    double detection_max_age_s = 0.5;
    double pose_extrapolation_s = 0.05;
    double relocate_horizon_s = 1.5;
    bool relocate_end_at_rest = true;
    double relocate_speed = 2.0;
    double guide_distance_m = 2.5;
    double guide_stuck_radius_m = 0.75;
    double guide_stuck_s = 1.5;
    double guide_lookahead_m = 4.0;
    int guide_max_expansions = 10000;
    double link_loss_land_s = 5.0;
    double low_battery = 0.15;
    double arrive_tolerance_m = 0.15;

    predict::PredictorConfig predictor;
    map::MapConfig map;
    search::SearchConfig search;
    search::GridSearchConfig grid;
    corridor::CorridorConfig corridor;
    backend::BackendConfig backend;

    static TrackerConfig from_params(const Params& params);
    // kInvalidArgument for an empty fence, a take-off height outside it, timeouts out of order,
    // a guide distance inside the stand-off, or limits the planners disagree on (the back-end
    // may not allow more than the search).
    Status validate() const;
    // Every brake the tracker plans: this deceleration, never above the back-end's a_max.
    BrakeConfig brakes() const;
    // How far around the vehicle unknown space is not free at `speed`: with unknown_near_stop
    // the gentle brake's distance, the distance flown over one replan latency before a brake
    // can start, and the body's unknown inflation, never less than the map's near radius;
    // without it the map's near radius. Speeds above top_speed() count as it.
    double unknown_near_radius(double speed) const;
    // The fastest any plan flies: the search's and the back-end's speed limits.
    double top_speed() const;
};

}  // namespace kestrel::tracker
