// Run-time parameters of core/tracker: X(type, name, default, min, max, description), see
// param_list.hpp. Names start with "tracker_".
#pragma once

#define KESTREL_TRACKER_PARAMS(X)                                                              \
    X(double, tracker_takeoff_height_m, 1.5, 0.3, 20.0, "climb to this height above take-off") \
    X(double, tracker_replan_latency_s, 0.05, 0.0, 0.5,                                        \
      "plans start this far ahead on the committed trajectory, where they are stitched")       \
    X(double, tracker_relocate_timeout_s, 0.4, 0.05, 10.0,                                     \
      "no detection for this long: re-locate (authors: 0.4 s)")                                \
    X(double, tracker_hold_timeout_s, 4.0, 0.1, 60.0,                                          \
      "no detection for this long: stop and hover (HOLD), keep looking")                       \
    X(double, tracker_standoff_distance_m, 1.2, 0.0, 10.0,                                     \
      "wanted horizontal distance to the target")                                              \
    X(double, tracker_standoff_height_m, 0.2, -5.0, 10.0, "wanted height above the target")    \
    X(double, tracker_goal_lead_s, 0.0, 0.0, 2.0,                                              \
      "tracking plans aim at the stand-off point of the target this far in the future")        \
    X(double, tracker_min_target_distance_m, 0.8, 0.0, 10.0,                                   \
      "a plan passing nearer the predicted target than this (horizontally) is rejected")       \
    X(double, tracker_fence_min_x, -100.0, -1.0e4, 1.0e4, "geofence box, world ENU, m")        \
    X(double, tracker_fence_min_y, -100.0, -1.0e4, 1.0e4, "geofence box, world ENU, m")        \
    X(double, tracker_fence_max_x, 100.0, -1.0e4, 1.0e4, "geofence box, world ENU, m")         \
    X(double, tracker_fence_max_y, 100.0, -1.0e4, 1.0e4, "geofence box, world ENU, m")         \
    X(double, tracker_min_altitude_m, 0.5, -100.0, 1000.0, "lowest z any plan may reach")      \
    X(double, tracker_max_altitude_m, 2.6, -100.0, 1000.0, "highest z any plan may reach")     \
    X(int, tracker_yaw_mode, 0, 0, 1, "0: face along the trajectory, 1: face the target")      \
    X(double, tracker_yaw_rate_max, 2.0, 0.1, 20.0, "yaw-rate limit, rad/s")                   \
    X(double, tracker_yaw_accel_max, 6.0, 0.1, 100.0, "yaw-acceleration limit, rad/s^2")       \
    X(double, tracker_yaw_along_speed, 0.8, 0.0, 50.0,                                         \
      "mode 0: face along the trajectory above this speed, towards the target below it")       \
    X(double, tracker_yaw_target_keep_rad, 1.3, 0.0, 3.2,                                      \
      "mode 0: at most this far off the heading may the target be (camera coverage - margin)") \
    X(double, tracker_yaw_max_off_path_rad, 0.5, 0.0, 3.2,                                     \
      "mode 0: largest turn off the direction of travel (inside the depth camera's view)")     \
    X(double, tracker_brake_accel, 3.5, 0.5, 50.0, "deceleration of braking trajectories")     \
    X(int, tracker_safe_stop_points, 0, 0, 8,                                                  \
      "earlier points of a plan tried for a safe stop when its end has none (0: end only)")    \
    X(bool, tracker_unknown_near_stop, false, 0, 1,                                            \
      "unknown space within the vehicle's stopping distance is not free (beyond the map's)")   \
    X(double, tracker_safety_step_s, 0.01, 0.001, 0.1,                                         \
      "sample step of the per-cycle collision check of the committed trajectory")              \
    X(int, tracker_safety_max_samples, 800, 10, 100000, "sample budget of that check")         \
    X(double, tracker_min_remaining_s, 0.4, 0.0, 5.0,                                          \
      "when the committed trajectory ends sooner than this and no plan comes, brake")          \
    X(double, tracker_detection_max_age_s, 0.5, 0.01, 5.0,                                     \
      "detections older than this (against the newest pose) are rejected as late")             \
    X(double, tracker_pose_extrapolation_s, 0.05, 0.0, 1.0,                                    \
      "detections newer than the newest pose by more than this are rejected as future")        \
    X(double, tracker_relocate_horizon_s, 1.5, 0.0, 10.0,                                      \
      "re-locating follows the predicted path this long after the last detection")             \
    X(bool, tracker_relocate_end_at_rest, true, 0, 1,                                          \
      "re-locating ends at rest (else at the predicted target velocity)")                      \
    X(double, tracker_relocate_speed, 2.0, 0.1, 20.0, "nominal speed along re-locating paths") \
    X(double, tracker_guide_distance_m, 2.5, 0.0, 100.0,                                       \
      "stuck while the target is farther than this: plan along a grid path (0: never)")        \
    X(double, tracker_guide_stuck_radius_m, 0.75, 0.0, 10.0,                                   \
      "stuck: the vehicle has not left a circle of this radius for tracker_guide_stuck_s")     \
    X(double, tracker_guide_stuck_s, 1.5, 0.1, 60.0,                                           \
      "how long the vehicle must stay in that circle to be stuck")                             \
    X(double, tracker_guide_lookahead_m, 4.0, 0.2, 20.0,                                       \
      "guided plans fly this much of the grid path, to rest at its end")                       \
    X(int, tracker_guide_max_expansions, 10000, 1, 1000000,                                    \
      "expansion budget of a guided plan's coarse grid search (within the grid budget)")       \
    X(double, tracker_link_loss_land_s, 5.0, 0.0, 600.0,                                       \
      "link lost this long: land when it returns (0: never)")                                  \
    X(double, tracker_low_battery, 0.15, 0.0, 1.0, "battery share at which the vehicle lands") \
    X(double, tracker_arrive_tolerance_m, 0.15, 0.01, 2.0,                                     \
      "take-off reached when within this of its height")
