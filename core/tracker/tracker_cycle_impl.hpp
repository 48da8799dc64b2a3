// The tracker's state machine and planning cycle (included by tracker.hpp).
//
// Every cycle: advance the committed trajectory, check it against the newest map (not only when
// replanning), apply commands and vehicle conditions (override, link, battery), then run the
// state. A colliding trajectory that the cycle could not replace is replaced by a brake that
// starts now (EMERGENCY).
#pragma once

namespace kestrel::tracker {

template <typename Caps>
const CycleStatus& Tracker<Caps>::plan_cycle(Timestamp now) {
    const Timestamp t0 = stopwatch_now();
    status_ = CycleStatus();
    status_.stamp = now;
    status_.predict_us = predict_us_since_cycle_;  // prediction runs as detections arrive
    predict_us_since_cycle_ = 0;
    ++counters_.cycles;
    committed_.advance(now);

    CollisionCheck check;
    const FencedMap fenced(map_, fence());
    if (airborne_state() && state_ != TrackerState::kTakeoff && committed_.covers(now)) {
        check = check_committed(committed_, fenced, now, config_.safety_step_s,
                                config_.safety_max_samples);
        // A trajectory that ends moving continues, if nothing else comes, as a brake from its
        // end: that has to stay free too.
        if (!check.collides) {
            const traj::KinematicState end = committed_.planned_end_state();
            BrakeConfig brake;
            brake.brake_accel = config_.brake_accel;
            brake.max_accel = config_.backend.max_accel;
            if (end.v.norm() > 1.0e-3 && !plan_brake(end, fenced, brake).ok()) {
                check.collides = true;
                check.time_to_collision_s = (committed_.end_time() - now).seconds();
            }
        }
    }
    const bool safety_ok = !check.collides;
    status_.safety_ok = safety_ok;
    if (!safety_ok) ++counters_.safety_violations;
    if (reset_seen_) {
        status_.reason = TransitionReason::kEstimatorReset;
        reset_seen_ = false;
    }

    handle_command(now);
    if (!handle_vehicle_conditions(now)) run_state(now, safety_ok, check);

    const predict::TargetPrediction& prediction = current_prediction();
    if (prediction.has_value() && have_vehicle_) {
        status_.target_distance_m = (prediction.position(now) - vehicle_.position).head<2>().norm();
    }
    status_.state = state_;
    if (status_.reason == TransitionReason::kNone) status_.reason = last_reason_;
    status_.total_us = (stopwatch_now() - t0).us();
    return status_;
}

template <typename Caps>
void Tracker<Caps>::handle_command(Timestamp now) {
    const Command command = pending_command_;
    pending_command_ = Command::kNone;
    switch (command) {
        case Command::kNone:
            return;
        case Command::kTakeoff:
        case Command::kStartTracking:
            tracking_wanted_ = tracking_wanted_ || command == Command::kStartTracking;
            if (state_ == TrackerState::kIdle) {
                enter(TrackerState::kTakeoff, TransitionReason::kCommand, now);
            } else if (state_ == TrackerState::kPilotControl) {
                // Commanded again after an override: hover where it is, re-enter offboard.
                enter(TrackerState::kHold, TransitionReason::kCommand, now);
            }
            return;
        case Command::kStopTracking:
            tracking_wanted_ = false;
            if (state_ == TrackerState::kTracking || state_ == TrackerState::kRelocating ||
                state_ == TrackerState::kWaitForTarget) {
                enter(TrackerState::kHold, TransitionReason::kCommand, now);
            }
            return;
        case Command::kLand:
            tracking_wanted_ = false;
            if (state_ != TrackerState::kIdle && state_ != TrackerState::kLand)
                enter(TrackerState::kLand, TransitionReason::kCommand, now);
            return;
    }
}

// Override, link and battery; true when they decided this cycle.
template <typename Caps>
bool Tracker<Caps>::handle_vehicle_conditions(Timestamp now) {
    if (override_seen_) {
        override_seen_ = false;
        if (commanding()) {
            enter(TrackerState::kPilotControl, TransitionReason::kPilotOverride, now);
            return true;
        }
    }
    if (!airborne_state() || state_ == TrackerState::kLand) return false;
    if (vehicle_.battery_remaining >= 0.0 && vehicle_.battery_remaining < config_.low_battery) {
        enter(TrackerState::kLand, TransitionReason::kLowBattery, now);
        return true;
    }
    if (link_lost_) {
        if (config_.link_loss_land_s > 0.0 &&
            (now - link_lost_since_).seconds() > config_.link_loss_land_s) {
            enter(TrackerState::kLand, TransitionReason::kLinkLost, now);
            return true;
        }
        if (state_ != TrackerState::kHold && state_ != TrackerState::kEmergency) {
            enter(TrackerState::kHold, TransitionReason::kLinkLost, now);
            return true;
        }
    }
    return false;
}

template <typename Caps>
void Tracker<Caps>::run_state(Timestamp now, bool safety_ok, const CollisionCheck& check) {
    // Re-enter offboard after a resume (never after an override: that state does not command).
    if (commanding() && state_ != TrackerState::kTakeoff && have_vehicle_ &&
        vehicle_.mode != hal::FlightMode::kOffboard) {
        request(hal::AutopilotCommand::kEnterOffboard, now);
    }
    switch (state_) {
        case TrackerState::kIdle:
        case TrackerState::kPilotControl:
        case TrackerState::kCount:
            break;
        case TrackerState::kTakeoff:
            step_takeoff(now);
            break;
        case TrackerState::kWaitForTarget:
            if (target_ready(now))
                enter(TrackerState::kTracking, TransitionReason::kTargetSeen, now);
            break;
        case TrackerState::kTracking:
            step_tracking(now);
            break;
        case TrackerState::kRelocating:
            step_relocating(now, safety_ok);
            break;
        case TrackerState::kHold:
            if (tracking_wanted_ && !link_lost_ && target_ready(now))
                enter(TrackerState::kTracking, TransitionReason::kTargetSeen, now);
            break;
        case TrackerState::kEmergency:
            step_emergency(now);
            break;
        case TrackerState::kLand:
            if (have_vehicle_ && !vehicle_.armed) {
                enter(TrackerState::kIdle, TransitionReason::kLanded, now);
            } else if (vehicle_.mode != hal::FlightMode::kLand) {
                request(hal::AutopilotCommand::kLand, now);
            }
            break;
    }
    // The safety net: a colliding trajectory not replaced this cycle (or replaced too late:
    // the collision comes before the stitch point) is replaced by a brake starting now.
    if (!safety_ok && commanding() && state_ != TrackerState::kTakeoff) {
        const bool replaced = (status_.outcome == PlanOutcome::kCommitted &&
                               check.time_to_collision_s > config_.replan_latency_s) ||
                              status_.outcome == PlanOutcome::kEscapeCommitted;
        if (!replaced) {
            brake_from(now);
            status_.outcome = PlanOutcome::kBrakeCommitted;
            if (state_ != TrackerState::kEmergency)
                enter(TrackerState::kEmergency, TransitionReason::kCollisionAhead, now);
        }
    }
}

template <typename Caps>
void Tracker<Caps>::step_takeoff(Timestamp now) {
    if (!have_vehicle_) return;
    if (!vehicle_.armed) {
        request(hal::AutopilotCommand::kArm, now);
        return;
    }
    if (vehicle_.mode != hal::FlightMode::kOffboard) {
        request(hal::AutopilotCommand::kEnterOffboard, now);
        return;
    }
    expect_offboard_ = true;
    if (!climb_committed_) {
        traj::KinematicState from;
        from.p = hover_point_;
        traj::KinematicState to;
        to.p = takeoff_goal_;
        // Peak speed of a rest-to-rest quintic is 1.875 h / T: climb at about 1 m/s at most.
        const double height = (to.p - from.p).norm();
        const double duration = std::max(1.0, 1.875 * height / 1.0);
        candidate_.clear();
        const traj::PolynomialPiece climb = traj::boundary_quintic(from, to, duration);
        if (candidate_.push_back(climb.coeffs, climb.duration)) {
            committed_.clear();
            committed_.commit(candidate_, now);
            braking_ = false;
            climb_committed_ = true;
        }
        return;
    }
    if ((vehicle_.position - takeoff_goal_).norm() < config_.arrive_tolerance_m &&
        vehicle_.velocity.norm() < 0.3) {
        enter(tracking_wanted_ ? TrackerState::kWaitForTarget : TrackerState::kHold,
              TransitionReason::kAirborne, now);
    }
}

template <typename Caps>
void Tracker<Caps>::step_tracking(Timestamp now) {
    if (!have_detection_ || (now - last_detection_).seconds() > config_.relocate_timeout_s) {
        enter(TrackerState::kRelocating, TransitionReason::kTargetLost, now);
        step_relocating(now, status_.safety_ok);
        return;
    }
    if (plan_towards_target(now) != PlanOutcome::kCommitted) keep_flying_or_brake(now);
}

template <typename Caps>
void Tracker<Caps>::step_relocating(Timestamp now, bool safety_ok) {
    if (target_ready(now) && last_detection_ >= state_entered_) {
        enter(TrackerState::kTracking, TransitionReason::kTargetSeen, now);
        if (plan_towards_target(now) != PlanOutcome::kCommitted) keep_flying_or_brake(now);
        return;
    }
    if (!have_detection_ || (now - last_detection_).seconds() > config_.hold_timeout_s) {
        enter(TrackerState::kHold, TransitionReason::kTargetLostLong, now);
        return;
    }
    // Planned once on entry, again only when newly seen obstacles cut the path.
    if (!relocate_planned_ || !safety_ok) {
        if (plan_relocation(now) == PlanOutcome::kCommitted) {
            relocate_planned_ = true;
            return;
        }
    }
    if (status_.outcome != PlanOutcome::kCommitted) keep_flying_or_brake(now);
}

template <typename Caps>
void Tracker<Caps>::step_emergency(Timestamp now) {
    // Keep trying to plan a way out; when braking is over, hover (HOLD).
    PlanOutcome outcome = PlanOutcome::kNotPlanned;
    if (tracking_wanted_ && target_ready(now)) {
        outcome = plan_towards_target(now);
        if (outcome == PlanOutcome::kCommitted)
            enter(TrackerState::kTracking, TransitionReason::kPlanRecovered, now);
    }
    if (outcome != PlanOutcome::kCommitted && now >= committed_.end_time())
        enter(TrackerState::kHold, TransitionReason::kStopped, now);
}

template <typename Caps>
PlanOutcome Tracker<Caps>::plan_towards_target(Timestamp now) {
    const predict::TargetPrediction& prediction = current_prediction();
    if (!prediction.has_value()) return status_.outcome = PlanOutcome::kNoPrediction;
    if (now < planner_failure_until_) return injected_plan_failure();
    const Timestamp start_time = now + Duration::from_seconds(config_.replan_latency_s);
    const traj::KinematicState start = plan_start(start_time);
    const FencedMap fenced(map_, fence());
    // A plan may not come nearer the person than the minimum; when the person already comes
    // nearer (walking at the vehicle), it must at least do better than flying on would.
    double flying_on = std::numeric_limits<double>::infinity();
    committed_.sample(start_time, 0.05, 200, [&](Timestamp t, const traj::KinematicState& s) {
        const Timestamp clamped = prediction.clamp_time(t);
        flying_on = std::min(flying_on, (prediction.position(clamped) - s.p).head<2>().norm());
        return true;
    });
    const double allowed = std::min(config_.min_target_distance_m, flying_on + 1.0e-3);
    PlanOutcome outcome = PlanOutcome::kNotPlanned;
    // The stand-off plan first; if it passes too near the person, one retreat plan towards a
    // point twice as far out (bounded work: at most two searches per cycle).
    for (int attempt = 0; attempt < 2; ++attempt) {
        const double distance = config_.standoff_distance_m * (attempt == 0 ? 1.0 : 2.0);
        const StandoffFuture goal(prediction, start_time, start.p,
                                  Standoff{distance, config_.standoff_height_m}, fence());
        outcome = pipeline_.plan_tracking(fenced, start, goal, candidate_, status_);
        // A start whose point is free but from which no primitive is (the vehicle hovering at
        // the edge of an inflated margin) is as stuck as a start inside it.
        const bool boxed_in =
            status_.search == search::SearchStatus::kNoPath && status_.expansions <= 1;
        if (status_.search == search::SearchStatus::kStartOccupied || boxed_in ||
            status_.corridor == corridor::CorridorStatus::kStartBlocked)
            return status_.outcome = escape(start_time, start, fenced);
        if (outcome == PlanOutcome::kCommitted &&
            min_target_distance(candidate_.view(), start_time, prediction, 0.05) < allowed)
            outcome = PlanOutcome::kTooCloseToTarget;
        if (outcome != PlanOutcome::kTooCloseToTarget) break;
    }
    if (outcome == PlanOutcome::kTooCloseToTarget) {
        // No plan keeps away from the person: step straight back from them (checked free and
        // within limits), or at least stop instead of flying on towards them.
        ++counters_.plans_failed;
        if (retreat_from_target(start_time, start, prediction, fenced)) {
            return status_.outcome = PlanOutcome::kEscapeCommitted;
        }
        brake_from(start_time);
        return status_.outcome = PlanOutcome::kTooCloseToTarget;
    }
    return commit_plan(outcome, start_time, fenced);
}

template <typename Caps>
PlanOutcome Tracker<Caps>::plan_relocation(Timestamp now) {
    if (now < planner_failure_until_) return injected_plan_failure();
    const predict::TargetPrediction& prediction = current_prediction();
    const Timestamp start_time = now + Duration::from_seconds(config_.replan_latency_s);
    const traj::KinematicState start = plan_start(start_time);
    const Eigen::Vector3d goal =
        clamp_into(fence(), last_seen_ + Eigen::Vector3d(0.0, 0.0, config_.standoff_height_m), 0.1);
    const PredictedPath predicted(prediction, last_detection_, config_.relocate_horizon_s,
                                  config_.standoff_height_m);
    Eigen::Vector3d end_velocity = Eigen::Vector3d::Zero();
    if (!config_.relocate_end_at_rest && prediction.has_value()) {
        end_velocity = prediction.velocity(last_detection_ +
                                           Duration::from_seconds(config_.relocate_horizon_s));
        const double limit = 0.8 * config_.backend.max_speed;
        if (end_velocity.norm() > limit) end_velocity *= limit / end_velocity.norm();
    }
    const FencedMap fenced(map_, fence());
    PlanOutcome outcome = pipeline_.plan_relocating(fenced, start, goal,
                                                    prediction.has_value() ? &predicted : nullptr,
                                                    end_velocity, candidate_, status_);
    if (status_.grid == search::GridStatus::kStartOccupied ||
        status_.corridor == corridor::CorridorStatus::kStartBlocked)
        return status_.outcome = escape(start_time, start, fenced);
    return commit_plan(outcome, start_time, fenced);
}

// inject_planner_failure(): the cycle ends as if the front end had found no path.
template <typename Caps>
PlanOutcome Tracker<Caps>::injected_plan_failure() {
    ++counters_.plans_failed;
    ++counters_.plans_failed_injected;
    return status_.outcome = PlanOutcome::kSearchFailed;
}

// The end of every tracking or re-locating plan: a validated plan is flown only when the
// vehicle can still stop from its end; then it is stitched in at `start_time`.
template <typename Caps>
PlanOutcome Tracker<Caps>::commit_plan(PlanOutcome outcome, Timestamp start_time,
                                       const map::OccupancyQuery& fenced) {
    if (outcome == PlanOutcome::kCommitted && !stop_is_safe(candidate_, fenced))
        outcome = PlanOutcome::kNoSafeStop;
    if (outcome == PlanOutcome::kCommitted) {
        committed_.commit(candidate_, start_time);
        braking_ = false;
        ++counters_.plans_committed;
    } else {
        ++counters_.plans_failed;
    }
    return status_.outcome = outcome;
}

template <typename Caps>
bool Tracker<Caps>::retreat_from_target(Timestamp start_time, const traj::KinematicState& start,
                                        const predict::TargetPrediction& prediction,
                                        const map::OccupancyQuery& fenced) {
    // Where the person will be in a second, and a point the stand-off distance from there,
    // directly away from them.
    const Eigen::Vector3d person = prediction.position(
        std::min(start_time + Duration::from_seconds(1.0), prediction.valid_until()));
    Eigen::Vector2d away = (start.p - person).head<2>();
    if (away.norm() < 1.0e-3) away = -start.v.head<2>();
    if (away.norm() < 1.0e-3) away = Eigen::Vector2d(-1.0, 0.0);
    away.normalize();
    traj::KinematicState to;
    to.p = clamp_into(
        fence(),
        Eigen::Vector3d(person.x() + away.x() * config_.standoff_distance_m,
                        person.y() + away.y() * config_.standoff_distance_m, start.p.z()),
        0.1);
    return commit_short_move(start_time, start, to, &fenced, 1.5);
}

// A single quintic to rest at `to`, committed only when every sample is clear (see below), its
// acceleration within a_max and its speed within v_max.
template <typename Caps>
bool Tracker<Caps>::commit_short_move(Timestamp start_time, const traj::KinematicState& start,
                                      const traj::KinematicState& to,
                                      const map::OccupancyQuery* map, double speed) {
    const double distance = (to.p - start.p).norm();
    const double duration = std::max(0.8, 1.875 * distance / speed + start.v.norm() / 2.0);
    const traj::PolynomialPiece piece = traj::boundary_quintic(start, to, duration);
    const int steps = static_cast<int>(std::ceil(duration / 0.02));
    for (int k = 0; k <= steps; ++k) {
        const traj::KinematicState s = piece.state(duration * k / steps);
        // With a map: free in it. Without (leaving an obstacle's margin, where nothing is free):
        // the body itself clear of occupied voxels by half the margin.
        const bool clear = map != nullptr ? map->is_free(s.p)
                                          : map_.voxel_state(s.p) != map::VoxelState::kOccupied &&
                                                map_.nearest_occupied_distance(
                                                    s.p, config_.map.inflation_radius) >=
                                                    0.5 * config_.map.inflation_radius;
        if (!clear || s.a.norm() > config_.backend.max_accel ||
            s.v.norm() > config_.backend.max_speed) {
            return false;
        }
    }
    candidate_.clear();
    if (!candidate_.push_back(piece.coeffs, piece.duration)) return false;
    committed_.commit(candidate_, start_time);
    braking_ = true;  // it ends at rest and is not a tracking plan
    ++counters_.escapes;
    return true;
}

// The plan would start inside the inflated margin of an obstacle (tracking errors and the
// margin's voxel rounding put the vehicle there): no planner starts from such a point, so move
// to the nearest free point first, slowly, along a path that keeps the body itself off occupied
// voxels. The planners take over from there in the next cycles.
template <typename Caps>
PlanOutcome Tracker<Caps>::escape(Timestamp start_time, const traj::KinematicState& start,
                                  const map::OccupancyQuery& fenced) {
    ++counters_.plans_failed;
    Eigen::Vector3d goal;
    if (!find_escape_point(fenced, start.p, 2.0 * config_.map.inflation_radius,
                           2.0 * config_.corridor.overlap_m, goal)) {
        return PlanOutcome::kSearchFailed;
    }
    traj::KinematicState to;
    to.p = goal;
    return commit_short_move(start_time, start, to, nullptr, 0.5) ? PlanOutcome::kEscapeCommitted
                                                                  : PlanOutcome::kSearchFailed;
}

// No new plan this cycle: the committed trajectory keeps flying, unless it ends soon while
// still moving; then a brake is stitched in at the usual point.
template <typename Caps>
void Tracker<Caps>::keep_flying_or_brake(Timestamp now) {
    const Timestamp start_time = now + Duration::from_seconds(config_.replan_latency_s);
    const double remaining = (committed_.end_time() - start_time).seconds();
    if (committed_.empty()) {
        brake_from(now);
    } else if (remaining < config_.min_remaining_s &&
               committed_.planned_end_state().v.norm() > 0.1) {
        brake_from(start_time);
        status_.outcome = PlanOutcome::kBrakeCommitted;
    }
}

// A trajectory that ends moving is only flown when the vehicle can still stop from its end:
// if no later plan comes, that brake is what it will fly.
template <typename Caps>
bool Tracker<Caps>::stop_is_safe(const Trajectory& trajectory, const map::OccupancyQuery& map) {
    const traj::KinematicState end = trajectory.state(trajectory.duration());
    if (end.v.norm() < 1.0e-3) return true;
    BrakeConfig brake;
    brake.brake_accel = config_.brake_accel;
    brake.max_accel = config_.backend.max_accel;
    return plan_brake(end, map, brake).ok();
}

template <typename Caps>
bool Tracker<Caps>::brake_from(Timestamp start) {
    const traj::KinematicState from = plan_start(start);
    const FencedMap fenced(map_, fence());
    BrakeConfig brake;
    brake.brake_accel = config_.brake_accel;
    brake.max_accel = config_.backend.max_accel;
    const BrakePlan plan = plan_brake(from, fenced, brake);
    // Replacing a brake in progress with an unverified one only restarts its deceleration
    // ramp (the vehicle would stop later, not sooner): keep the one being flown.
    if (!plan.ok() && braking_ && !committed_.empty()) return false;
    candidate_.clear();
    if (!candidate_.push_back(plan.piece.coeffs, plan.piece.duration)) return false;
    committed_.commit(candidate_, start);
    braking_ = true;
    ++counters_.brakes;
    if (!plan.ok()) ++counters_.unverified_brakes;
    return plan.ok();
}

template <typename Caps>
void Tracker<Caps>::enter(TrackerState next, TransitionReason reason, Timestamp now) {
    if (next == state_) return;
    state_ = next;
    state_entered_ = now;
    last_reason_ = reason;
    status_.reason = reason;
    ++counters_.transitions;
    switch (next) {
        case TrackerState::kTakeoff:
            climb_committed_ = false;
            committed_.clear();
            hover_point_ = vehicle_.position;
            takeoff_goal_ = clamp_into(
                fence(), vehicle_.position + Eigen::Vector3d(0.0, 0.0, config_.takeoff_height_m),
                0.0);
            break;
        case TrackerState::kRelocating:
            relocate_planned_ = false;
            break;
        case TrackerState::kHold:
            if (committed_.empty()) {
                hover_point_ = vehicle_.position;
                brake_from(now);
            } else {
                brake_from(now + Duration::from_seconds(config_.replan_latency_s));
            }
            break;
        case TrackerState::kPilotControl:
        case TrackerState::kLand:
        case TrackerState::kIdle:
            expect_offboard_ = false;
            committed_.clear();
            if (next == TrackerState::kLand) request(hal::AutopilotCommand::kLand, now);
            break;
        default:
            break;
    }
}

template <typename Caps>
void Tracker<Caps>::request(hal::AutopilotCommand command, Timestamp now, double value) {
    // At most one request of a kind per second: the autopilot needs time to act and answer.
    const auto kind = static_cast<std::size_t>(command);
    if (kind >= kRequestKinds) return;
    if (requested_[kind] && (now - last_request_[kind]).seconds() < 1.0) return;
    requests_.push_overwrite(Request{command, value});
    last_request_[kind] = now;
    requested_[kind] = true;
    if (command == hal::AutopilotCommand::kEnterOffboard) expect_offboard_ = true;
}

template <typename Caps>
traj::KinematicState Tracker<Caps>::plan_start(Timestamp start) const {
    if (committed_.covers(start)) return committed_.state_at(start);
    traj::KinematicState s;
    s.p = committed_.empty() ? vehicle_.position : committed_.state_at(start).p;
    s.v = committed_.empty() ? vehicle_.velocity : Eigen::Vector3d::Zero();
    return s;
}

template <typename Caps>
bool Tracker<Caps>::target_ready(Timestamp now) const {
    return have_detection_ && current_prediction().has_value() &&
           (now - last_detection_).seconds() <= config_.relocate_timeout_s;
}

template <typename Caps>
bool Tracker<Caps>::commanding() const {
    return state_ == TrackerState::kTakeoff || airborne_state();
}

template <typename Caps>
bool Tracker<Caps>::airborne_state() const {
    switch (state_) {
        case TrackerState::kTakeoff:
        case TrackerState::kWaitForTarget:
        case TrackerState::kTracking:
        case TrackerState::kRelocating:
        case TrackerState::kHold:
        case TrackerState::kEmergency:
            return true;
        default:
            return false;
    }
}

}  // namespace kestrel::tracker
