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

BrakePlan evaluate(const traj::KinematicState& from, double duration,
                   const map::OccupancyQuery& map, const BrakeConfig& config) {
    traj::KinematicState to;
    to.p = from.p + from.v * (0.5 * duration);
    BrakePlan plan;
    plan.piece = traj::boundary_quintic(from, to, duration);
    plan.free = true;
    plan.within_limits = true;
    const int steps = std::max(1, static_cast<int>(std::ceil(duration / config.check_step_s)));
    for (int k = 0; k <= steps; ++k) {
        const double t = duration * k / steps;
        if (plan.piece.acceleration(t).norm() > config.max_accel + 1.0e-6)
            plan.within_limits = false;
        ++plan.samples;
        if (!map.is_free(plan.piece.position(t))) plan.free = false;
    }
    return plan;
}

}  // namespace

BrakePlan plan_brake(const traj::KinematicState& from, const map::OccupancyQuery& map,
                     const BrakeConfig& config) {
    const double speed = from.v.norm();
    const double gentle =
        std::max(kMinDuration, kPeakOverMean * speed / std::max(config.brake_accel, 1.0e-3));
    const double hardest =
        std::max(kMinDuration, kPeakOverMean * speed / std::max(config.max_accel, 1.0e-3));
    // Candidates: gentle, two steps harder, the hardest, then longer ones.
    const double candidates[] = {gentle,
                                 gentle + (hardest - gentle) / 3.0,
                                 gentle + 2.0 * (hardest - gentle) / 3.0,
                                 hardest,
                                 gentle * 1.3,
                                 gentle * 1.7};
    BrakePlan hardest_plan;
    bool have_hardest = false;
    int samples = 0;
    for (const double duration : candidates) {
        BrakePlan plan = evaluate(from, duration, map, config);
        samples += plan.samples;
        if (plan.ok()) {
            plan.samples = samples;
            return plan;
        }
        if (duration == hardest && !have_hardest) {
            hardest_plan = plan;
            have_hardest = true;
        }
    }
    hardest_plan.samples = samples;
    return hardest_plan;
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
