#include "backend/trajectory_validator.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace kestrel::backend {

namespace {

bool state_matches(const traj::KinematicState& actual, const traj::KinematicState& wanted,
                   double tolerance) {
    const double scale_p = std::max(1.0, wanted.p.lpNorm<Eigen::Infinity>());
    return (actual.p - wanted.p).norm() <= tolerance * scale_p &&
           (actual.v - wanted.v).norm() <= tolerance * std::max(1.0, wanted.v.norm()) &&
           (actual.a - wanted.a).norm() <= tolerance * std::max(1.0, wanted.a.norm());
}

}  // namespace

ValidationReport validate_trajectory(const traj::TrajectoryView& trajectory,
                                     const IVector<Eigen::AlignedBox3d>& corridor,
                                     const map::OccupancyQuery& map,
                                     const traj::KinematicState& start,
                                     const traj::KinematicState& end, const BackendConfig& config) {
    ValidationReport report;
    const double total = trajectory.duration();
    if (trajectory.empty() || corridor.empty() || !std::isfinite(total)) {
        report.failure = ValidationFailure::kNotFinite;
        return report;
    }
    const double dt = config.sample_step_s;
    const double needed = std::ceil(total / dt) + 1.0;
    if (!(needed <= static_cast<double>(config.max_samples))) {
        report.failure = ValidationFailure::kSampleBudget;
        return report;
    }
    if (!state_matches(trajectory.state(0.0), start, config.boundary_tolerance) ||
        !state_matches(trajectory.state(total), end, config.boundary_tolerance)) {
        report.failure = ValidationFailure::kBoundary;
        return report;
    }
    const double speed_bound = config.max_speed + config.speed_tolerance;
    const double accel_bound = config.max_accel + config.accel_tolerance;
    std::size_t last_box = 0;  // consecutive samples are usually in the same cube
    const auto in_corridor = [&](const Eigen::Vector3d& p) {
        if (corridor[last_box].exteriorDistance(p) <= config.corridor_tolerance_m) return true;
        for (std::size_t i = 0; i < corridor.size(); ++i) {
            if (corridor[i].exteriorDistance(p) <= config.corridor_tolerance_m) {
                last_box = i;
                return true;
            }
        }
        return false;
    };
    const auto fail = [&](ValidationFailure why, double t) {
        report.failure = why;
        report.failure_time_s = t;
        return false;
    };
    report.samples = static_cast<int>(
        trajectory.sample(dt, static_cast<std::size_t>(config.max_samples),
                          [&](double t, std::size_t, const traj::KinematicState& s) {
                              if (!s.all_finite()) return fail(ValidationFailure::kNotFinite, t);
                              const double speed = s.v.norm();
                              const double accel = s.a.norm();
                              report.max_speed = std::max(report.max_speed, speed);
                              report.max_accel = std::max(report.max_accel, accel);
                              if (!in_corridor(s.p)) return fail(ValidationFailure::kCorridor, t);
                              if (!map.is_free(s.p)) return fail(ValidationFailure::kCollision, t);
                              if (speed > speed_bound) return fail(ValidationFailure::kVelocity, t);
                              if (accel > accel_bound)
                                  return fail(ValidationFailure::kAcceleration, t);
                              return true;
                          }));
    return report;
}

}  // namespace kestrel::backend
