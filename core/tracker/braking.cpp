#include "tracker/braking.hpp"

#include <algorithm>
#include <cmath>

#include "traj/boundary_quintic.hpp"

namespace kestrel::tracker {

namespace {

// A velocity profile v0 (1 - s(t/T)) with s the smooth step 3x^2 - 2x^3 peaks at 1.5 v0 / T
// and covers v0 T / 2.
constexpr double kPeakOverMean = 1.5;
constexpr double kMinDuration = 0.3;
constexpr double kAtRestSpeed = 1.0e-3;  // m/s: slower than this, a trajectory ends at rest

// Samples one piece against the limit and the map; clears the flags it finds broken.
template <typename Plan>
void check_piece(const traj::PolynomialPiece& piece, const map::OccupancyQuery& map,
                 const BrakeConfig& config, Plan& plan) {
    const int steps =
        std::max(1, static_cast<int>(std::ceil(piece.duration / config.check_step_s)));
    for (int k = 0; k <= steps; ++k) {
        const double t = piece.duration * k / steps;
        if (piece.acceleration(t).norm() > config.max_accel + 1.0e-6) plan.within_limits = false;
        ++plan.samples;
        if (!map.is_free(piece.position(t))) {
            plan.free = false;
            ++plan.blocked;
        }
    }
}

BrakePlan evaluate(const traj::KinematicState& from, double duration,
                   const map::OccupancyQuery& map, const BrakeConfig& config) {
    traj::KinematicState to;
    to.p = from.p + from.v * (0.5 * duration);
    BrakePlan plan;
    plan.piece = traj::boundary_quintic(from, to, duration);
    plan.free = true;
    plan.within_limits = true;
    check_piece(plan.piece, map, config, plan);
    return plan;
}

// Gentle, two steps harder, the hardest, then longer ones (a high start acceleration can make
// the gentle one exceed the limit).
constexpr int kCandidates = 6;
constexpr int kHardest = 3;
void brake_durations(double speed, const BrakeConfig& config, double (&out)[kCandidates]) {
    const double gentle =
        std::max(kMinDuration, kPeakOverMean * speed / std::max(config.brake_accel, 1.0e-3));
    const double hardest =
        std::max(kMinDuration, kPeakOverMean * speed / std::max(config.max_accel, 1.0e-3));
    out[0] = gentle;
    out[1] = gentle + (hardest - gentle) / 3.0;
    out[2] = gentle + 2.0 * (hardest - gentle) / 3.0;
    out[kHardest] = hardest;
    out[4] = gentle * 1.3;
    out[5] = gentle * 1.7;
}

// The trajectory being flown and, when it ends moving, the brake flown after its end.
struct FlownPath {
    const traj::TrajectoryView& path;
    const traj::PolynomialPiece* after_end;  // null when nothing follows the path

    double end() const { return path.duration() + (after_end ? after_end->duration : 0.0); }
    bool ends_at_rest() const {
        return after_end ? after_end->velocity(after_end->duration).norm() < kAtRestSpeed
                         : path.velocity(path.duration()).norm() < kAtRestSpeed;
    }
    traj::KinematicState state(double s) const {
        const double into_brake = s - path.duration();
        if (after_end && into_brake > 0.0)
            return after_end->state(std::min(into_brake, after_end->duration));
        return path.state(s);
    }
};

// The path's state at warped time, with the chain rule: v = P' s', a = P'' s'^2 + P' s''.
traj::KinematicState warped_state(const FlownPath& path, double from_time, double duration,
                                  double t) {
    const double x = t / duration;
    const double s = from_time + duration * (x - x * x * x + 0.5 * x * x * x * x);
    const double rate = 1.0 - 3.0 * x * x + 2.0 * x * x * x;
    const double rate_change = 6.0 * (x * x - x) / duration;
    const traj::KinematicState on_path = path.state(s);
    traj::KinematicState out;
    out.p = on_path.p;
    out.v = on_path.v * rate;
    out.a = on_path.a * (rate * rate) + on_path.v * rate_change;
    return out;
}

PathBrake evaluate_path(const FlownPath& path, double from_time, double duration,
                        const map::OccupancyQuery& map, const BrakeConfig& config) {
    PathBrake plan;
    if (!path.ends_at_rest() && from_time + 0.5 * duration > path.end() + 1.0e-9) return plan;
    plan.free = true;
    plan.within_limits = true;
    const double step = duration / kPathBrakePieces;
    traj::KinematicState before = warped_state(path, from_time, duration, 0.0);
    for (int i = 0; i < kPathBrakePieces; ++i) {
        traj::KinematicState after;  // the last knot is exactly at rest
        if (i + 1 < kPathBrakePieces)
            after = warped_state(path, from_time, duration, step * (i + 1));
        else
            after.p = path.state(from_time + 0.5 * duration).p;
        plan.pieces[i] = traj::boundary_quintic(before, after, step);
        check_piece(plan.pieces[i], map, config, plan);
        before = after;
    }
    plan.piece_count = kPathBrakePieces;
    return plan;
}

// The first of the candidate durations whose brake (`evaluate(duration)`) is free and within
// limits, else the hardest; either way with the samples of every candidate tried.
template <typename Plan, typename Evaluate>
Plan first_verified(const double (&durations)[kCandidates], const Evaluate& evaluate) {
    Plan hardest_plan;
    int samples = 0;
    for (int i = 0; i < kCandidates; ++i) {
        Plan plan = evaluate(durations[i]);
        samples += plan.samples;
        if (plan.ok()) {
            plan.samples = samples;
            return plan;
        }
        if (i == kHardest) hardest_plan = plan;
    }
    hardest_plan.samples = samples;
    return hardest_plan;
}

}  // namespace

BrakePlan plan_brake(const traj::KinematicState& from, const map::OccupancyQuery& map,
                     const BrakeConfig& config) {
    double candidates[kCandidates];
    brake_durations(from.v.norm(), config, candidates);
    return first_verified<BrakePlan>(
        candidates, [&](double duration) { return evaluate(from, duration, map, config); });
}

PathBrake plan_path_brake(const traj::TrajectoryView& path, double from_time,
                          const map::OccupancyQuery& map, const BrakeConfig& config,
                          const traj::PolynomialPiece* after_end) {
    if (path.empty() || !std::isfinite(from_time)) return PathBrake{};
    const FlownPath flown{path, after_end};
    double candidates[kCandidates];
    brake_durations(path.velocity(from_time).norm(), config, candidates);
    return first_verified<PathBrake>(candidates, [&](double duration) {
        return evaluate_path(flown, from_time, duration, map, config);
    });
}

BrakeChoice choose_brake(const traj::KinematicState& from, const traj::TrajectoryView& flown,
                         double from_time, const map::OccupancyQuery& map,
                         const BrakeConfig& config) {
    BrakeChoice choice;
    choice.straight = plan_brake(from, map, config);
    choice.samples = choice.straight.samples;
    if (!choice.straight.ok() && !flown.empty()) {
        const traj::KinematicState end = flown.state(flown.duration());
        const bool ends_moving = end.v.norm() > kAtRestSpeed;
        BrakePlan after_end;
        if (ends_moving) {
            after_end = plan_brake(end, map, config);
            choice.samples += after_end.samples;
        }
        choice.along = plan_path_brake(flown, from_time, map, config,
                                       ends_moving ? &after_end.piece : nullptr);
        choice.samples += choice.along.samples;
    }
    const BrakePlan& straight = choice.straight;
    const PathBrake& along = choice.along;
    choice.verified = straight.ok() || along.ok();
    // Within limits or not matters less here than where it goes: the hardest brakes of a
    // curving start are often a few per cent over max_accel, straight or along the path.
    choice.use_path = !straight.ok() && along.piece_count > 0 &&
                      (along.ok() || (!choice.verified && along.blocked < straight.blocked));
    return choice;
}

SafeStop find_safe_stop(const traj::TrajectoryView& trajectory, double first, int points,
                        const map::OccupancyQuery& map, const BrakeConfig& config) {
    SafeStop out;
    if (trajectory.empty()) return out;
    const double total = trajectory.duration();
    // k = points + 1 is the end; k = points is one step short of it, k = 1 is `first`.
    const int earlier = total > first ? std::max(points, 0) : 0;
    for (int k = earlier + 1; k >= 1; --k) {
        const bool at_end = k == earlier + 1;
        const double t =
            at_end ? total : first + (total - first) * static_cast<double>(k - 1) / earlier;
        BrakePlan brake = plan_brake(trajectory.state(t), map, config);
        ++out.brakes_tried;
        out.samples += brake.samples;
        if (brake.ok()) {
            out.found = true;
            out.at_end = at_end;
            out.time = t;
            out.brake = brake;
            return out;
        }
    }
    return out;
}

}  // namespace kestrel::tracker
