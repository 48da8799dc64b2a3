// How the tracker plans and what it commits (included by tracker.hpp): the tracking and
// re-locating plans, and the moves flown when no planner can be: a retreat from the person, an
// escape out of an obstacle's margin, a single short quintic, a brake. Nothing is committed
// that was not checked against the map and the limits.
#pragma once

namespace kestrel::tracker {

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
    const Standoff standoff{config_.standoff_distance_m, config_.standoff_height_m};
    // The goal may be taken from further along the prediction: a plan aimed at where the person
    // is arrives some tenths of a second later, so a runner is followed that much further back.
    const Timestamp goal_time = start_time + Duration::from_seconds(config_.goal_lead_s);
    if (guidance_wanted(now, prediction.position(prediction.clamp_time(start_time)))) {
        // Stuck far from the person: this cycle's plan follows a grid path out. A cycle runs one
        // grid search or one hybrid A*, never both (the plan task's worst case); only a start
        // too near an obstacle for the coarse grid leaves the cycle to the hybrid A*.
        const StandoffFuture goal(prediction, goal_time, start.p, standoff, fence());
        double detour = 1.0;
        outcome = pipeline_.plan_guided(fenced, start, goal.position_at(0.0),
                                        config_.guide_lookahead_m, candidate_, status_, detour);
        if (status_.grid != search::GridStatus::kStartOccupied) {
            status_.guided = true;
            if (status_.corridor == corridor::CorridorStatus::kStartBlocked)
                return status_.outcome = escape(start_time, start, fenced);
            if (outcome == PlanOutcome::kCommitted &&
                min_target_distance(candidate_.view(), start_time, prediction, 0.05) < allowed)
                outcome = PlanOutcome::kTooCloseToTarget;
            outcome = commit_plan(outcome, start_time, fenced, true);
            if (outcome == PlanOutcome::kCommitted) ++counters_.guided_plans;
            // Guided until the way to the person is about straight (the hybrid A* finds that)
            // or a guided plan fails: then the hybrid A* plans, and being stuck starts over.
            constexpr double kStraightEnough = 1.25;
            if (outcome != PlanOutcome::kCommitted || detour < kStraightEnough) stop_guiding();
            return outcome;
        }
    }
    // The stand-off plan first; if it passes too near the person, one retreat plan towards a
    // point twice as far out, with what the first left of the cycle's work budget.
    for (int attempt = 0; attempt < 2; ++attempt) {
        if (attempt == 1 && !pipeline_.tracking_budget_left()) break;
        const StandoffFuture goal(
            prediction, goal_time, start.p,
            Standoff{standoff.distance_m * (attempt == 0 ? 1.0 : 2.0), standoff.height_m}, fence());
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
    return commit_plan(outcome, start_time, fenced, true);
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
    return commit_plan(outcome, start_time, fenced, false);
}

// Stuck: the target farther than the guide distance while the vehicle has not left a small
// circle for the stuck time (a pocket of obstacles the search's short horizon cannot see out
// of). From then on plans are guided along a grid path, until the target is near again or the
// grid path no longer goes round (plan_towards_target).
template <typename Caps>
bool Tracker<Caps>::guidance_wanted(Timestamp now, const Eigen::Vector3d& target) {
    if (!(config_.guide_distance_m > 0.0)) return false;
    const Eigen::Vector3d& p = vehicle_.position;
    const bool far = (target - p).head<2>().norm() > config_.guide_distance_m;
    if (!far || !stuck_anchor_valid_ ||
        (p - stuck_anchor_).head<2>().norm() > config_.guide_stuck_radius_m) {
        stuck_anchor_ = p;
        stuck_since_ = now;
        stuck_anchor_valid_ = true;
    }
    if (!far) guiding_ = false;
    if (far && now - stuck_since_ >= Duration::from_seconds(config_.guide_stuck_s)) guiding_ = true;
    return guiding_;
}

template <typename Caps>
void Tracker<Caps>::stop_guiding() {
    guiding_ = false;
    stuck_anchor_valid_ = false;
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
                                       const map::OccupancyQuery& fenced, bool earlier_stops) {
    if (outcome == PlanOutcome::kCommitted && !stop_is_safe(candidate_, fenced, earlier_stops))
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
// if no later plan comes, that brake is what it will fly. A trajectory too short to reach the
// next plan's stitch point (one replan latency on) gets that brake appended: the stream must
// never run past an end that is still moving (it would step to rest there).
template <typename Caps>
bool Tracker<Caps>::stop_is_safe(Trajectory& trajectory, const map::OccupancyQuery& map,
                                 bool earlier_stops) {
    const traj::KinematicState end = trajectory.state(trajectory.duration());
    if (end.v.norm() < 1.0e-3) return true;
    // No stop from the end (it runs on at the person's speed, often towards what they pass):
    // a tracking plan may be flown up to an earlier point that has one, then that stop. Later
    // plans replace it long before; only the next stitch point must come first.
    const SafeStop stop =
        find_safe_stop(trajectory.view(), config_.replan_latency_s,
                       earlier_stops ? config_.safe_stop_points : 0, map, config_.brakes());
    if (!stop.found) return false;
    if (stop.at_end) {
        if (trajectory.duration() < config_.replan_latency_s + 1.0e-6)
            return trajectory.push_back(stop.brake.piece.coeffs, stop.brake.piece.duration);
        return true;
    }
    trajectory.truncate(stop.time);
    if (!trajectory.push_back(stop.brake.piece.coeffs, stop.brake.piece.duration)) return false;
    ++counters_.earlier_stops;
    return true;
}

template <typename Caps>
bool Tracker<Caps>::brake_from(Timestamp start) {
    const FencedMap fenced(map_, fence());
    double local = 0.0;
    const traj::TrajectoryView flown = committed_.covers(start) ? committed_.path_at(start, local)
                                                                : traj::TrajectoryView(nullptr, 0);
    const BrakeChoice choice =
        choose_brake(plan_start(start), flown, local, fenced, config_.brakes());
    // Replacing a brake in progress with an unverified one only restarts its deceleration
    // ramp (the vehicle would stop later, not sooner): keep the one being flown.
    if (!choice.verified && braking_ && !committed_.empty()) return false;
    candidate_.clear();
    if (choice.use_path) {
        for (int i = 0; i < choice.along.piece_count; ++i) {
            const traj::PolynomialPiece& piece = choice.along.pieces[i];
            if (!candidate_.push_back(piece.coeffs, piece.duration)) return false;
        }
        ++counters_.path_brakes;
    } else if (!candidate_.push_back(choice.straight.piece.coeffs,
                                     choice.straight.piece.duration)) {
        return false;
    }
    committed_.commit(candidate_, start);
    braking_ = true;
    ++counters_.brakes;
    if (!choice.verified) ++counters_.unverified_brakes;
    return choice.verified;
}

}  // namespace kestrel::tracker
