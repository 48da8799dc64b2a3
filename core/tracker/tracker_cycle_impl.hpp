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
    pipeline_.begin_cycle();  // one work budget for every plan this cycle tries

    // Every query of the cycle sees one map: the layer of near unknown space is rebuilt here,
    // once (the timing budget counts it so), not in whichever check comes first.
    map_.refresh_unknown_layer();
    CollisionCheck check;
    const FencedMap fenced(map_, fence());
    if (airborne_state() && state_ != TrackerState::kTakeoff && committed_.covers(now)) {
        check = check_committed(committed_, fenced, now, config_.safety_step_s,
                                config_.safety_max_samples);
        // A trajectory that ends moving continues, if nothing else comes, as a brake from its
        // end: that has to stay free too.
        if (!check.collides) {
            const traj::KinematicState end = committed_.planned_end_state();
            if (end.v.norm() > 1.0e-3 && !plan_brake(end, fenced, config_.brakes()).ok()) {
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
void Tracker<Caps>::enter(TrackerState next, TransitionReason reason, Timestamp now) {
    if (next == state_) return;
    state_ = next;
    state_entered_ = now;
    last_reason_ = reason;
    status_.reason = reason;
    ++counters_.transitions;
    stop_guiding();  // being stuck is judged within one state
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
    return target_seen(have_detection_, current_prediction(), last_detection_, now,
                       config_.relocate_timeout_s);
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
