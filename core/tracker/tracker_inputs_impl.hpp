// Tracker inputs (included by tracker.hpp).
#pragma once

namespace kestrel::tracker {

template <typename Caps>
void Tracker<Caps>::on_vehicle_state(const hal::VehicleState& state) {
    if (!state.position.allFinite() || !state.velocity.allFinite() ||
        !state.orientation.coeffs().allFinite()) {
        rejects_.count(TrackerReject::kStateNotFinite);
        return;
    }
    VehiclePose pose;
    pose.stamp = state.stamp;
    pose.position = state.position;
    pose.orientation = state.orientation.normalized();
    pose.velocity = state.velocity;
    pose.reset_counter = state.reset_counter;
    bool was_reset = false;
    if (poses_.add(pose, &was_reset) != Status::kOk) return;  // counted by the history
    if (!have_vehicle_) {
        hover_point_ = state.position;
        map_.init(config_.map, state.position);
        // The climb is flown without a plan, so the column above the take-off spot is as free
        // as the bubble at its foot. Needed when near unknown space is inflated: the unseen
        // space beside the climb would otherwise block the vehicle at the top.
        if (config_.map.unknown_inflation_radius > 0.0) {
            const double step = std::max(0.5 * config_.map.free_bubble_radius, 0.1);
            for (double h = step; h < config_.takeoff_height_m + step; h += step)
                map_.mark_free_sphere(state.position + Eigen::Vector3d(0.0, 0.0, h),
                                      config_.map.free_bubble_radius);
        }
    } else if (was_reset) {
        // The estimator moved its frame: re-anchor what Kestrel keeps in world coordinates by
        // the jump (the vehicle itself did not move), and drop what cannot be moved exactly.
        const Eigen::Vector3d delta = estimator_jump(vehicle_, state);
        committed_.shift(delta);
        hover_point_ += delta;
        takeoff_goal_ += delta;
        last_seen_ += delta;
        stuck_anchor_ += delta;
        predictor_.restart();
        map_.init(config_.map, state.position);
        reset_seen_ = true;
        ++counters_.estimator_resets;
    }
    // A mode change nobody asked for while Kestrel flies is a pilot taking over.
    if (expect_offboard_ && state.mode != hal::FlightMode::kOffboard &&
        state.mode != hal::FlightMode::kUnknown && vehicle_.mode == hal::FlightMode::kOffboard) {
        override_seen_ = true;
    }
    vehicle_ = state;
    have_vehicle_ = true;
    // The window follows the vehicle whether or not depth frames arrive.
    map_.recenter(state.position);
    map_.set_vehicle_position(state.position);
    map_.set_unknown_near_radius(config_.unknown_near_radius(state.velocity.norm()));
}

template <typename Caps>
bool Tracker<Caps>::on_detection(const hal::TargetDetection& detection,
                                 const Eigen::Isometry3d& camera_to_body) {
    if (!detection.position.allFinite() || !camera_to_body.matrix().allFinite()) {
        rejects_.count(TrackerReject::kDetectionNotFinite);
        return false;
    }
    if (have_vehicle_ &&
        (vehicle_.stamp - detection.stamp).seconds() > config_.detection_max_age_s) {
        rejects_.count(TrackerReject::kDetectionLate);
        return false;
    }
    const Result<VehiclePose> pose =
        poses_.at(detection.stamp, Duration::from_seconds(config_.pose_extrapolation_s));
    if (!pose.ok()) {
        rejects_.count(pose.status() == Status::kNotReady ? TrackerReject::kDetectionFuture
                                                          : TrackerReject::kDetectionLate);
        return false;
    }
    const VehiclePose& p = pose.value();
    const Eigen::Vector3d world =
        p.position + p.orientation * (camera_to_body * detection.position);
    const Timestamp t0 = stopwatch_now();
    const predict::ObserveResult r = predictor_.observe({detection.stamp, world});
    predict_us_since_cycle_ += (stopwatch_now() - t0).us();
    if (!r.accepted) return false;
    ++counters_.detections_used;
    if (!have_detection_ || detection.stamp > last_detection_) {
        last_detection_ = detection.stamp;
        last_seen_ = world;
    }
    have_detection_ = true;
    return true;
}

template <typename Caps>
map::IntegrationReport Tracker<Caps>::on_depth_frame(map::DepthFrame& frame) {
    const Result<VehiclePose> pose =
        poses_.at(frame.stamp, Duration::from_seconds(config_.pose_extrapolation_s));
    if (!pose.ok()) {
        rejects_.count(TrackerReject::kDepthNoPose);
        map::IntegrationReport report;
        report.status = pose.status();
        return report;
    }
    frame.body.position = pose.value().position;
    frame.body.orientation = pose.value().orientation;
    // The person is masked out of the map where the prediction puts them (at the latest
    // detection before the predictor has a fit there), but only while they are seen: a lost
    // person's predicted box is where re-location flies to, and anything inside it would stay
    // unmapped while the vehicle flies into it (a trunk hit at 2.4 m/s in a hard mission).
    const predict::TargetPrediction& prediction = current_prediction();
    const bool recently_seen =
        have_detection_ && (frame.stamp - last_detection_).seconds() <= config_.relocate_timeout_s;
    frame.target.enabled = recently_seen;
    if (prediction.has_value()) {
        const Timestamp t = prediction.clamp_time(frame.stamp);
        frame.target.center = prediction.position(t);
    } else if (recently_seen) {
        frame.target.center = last_seen_;
    }
    // On the ground and climbing, the target cameras may not see the person standing in front
    // yet (they look up at them) while the depth camera sees their legs: unmasked, those would
    // be mapped as an obstacle that stays where the person stood, hidden behind them (masked)
    // while the vehicle follows, until it is too near to see. The climb is a vertical quintic
    // that does not consult the map, so frames can wait for the target or the end of it.
    if (state_ == TrackerState::kTakeoff && !frame.target.enabled) {
        ++counters_.depth_frames_deferred;
        map::IntegrationReport report;
        report.status = Status::kNotReady;
        return report;
    }
    map_.recenter(frame.body.position);
    ++counters_.depth_frames;
    return map_.integrate(frame);
}

}  // namespace kestrel::tracker
