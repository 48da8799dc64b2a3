// The last gate before a trajectory may be flown: dense samples (step <= 0.01 s, plus the end
// time) must all lie inside the corridor union and in free space of the inflated map, keep
// |v| <= v_max and |a| <= a_max (norms, with the configured tolerances), and the trajectory
// must start and end in the requested states. Independent of how the trajectory was made.
#pragma once

#include <Eigen/Geometry>

#include "backend/backend_config.hpp"
#include "backend/backend_status.hpp"
#include "base/static_vector.hpp"
#include "map/occupancy_query.hpp"
#include "traj/kinematic_state.hpp"
#include "traj/polynomial_piece.hpp"

namespace kestrel::backend {

struct ValidationReport {
    ValidationFailure failure = ValidationFailure::kNone;
    int samples = 0;
    double max_speed = 0.0;
    double max_accel = 0.0;
    double failure_time_s = 0.0;  // time of the first failing sample
    bool ok() const { return failure == ValidationFailure::kNone; }
};

ValidationReport validate_trajectory(const traj::TrajectoryView& trajectory,
                                     const IVector<Eigen::AlignedBox3d>& corridor,
                                     const map::OccupancyQuery& map,
                                     const traj::KinematicState& start,
                                     const traj::KinematicState& end, const BackendConfig& config);

}  // namespace kestrel::backend
