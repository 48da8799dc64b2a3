// Braking trajectories: from the state being flown to rest along the current direction of
// travel, with a smooth (quintic) deceleration profile, checked against the map and the limits.
// Used for HOLD, for EMERGENCY (the committed trajectory collides and no plan exists) and when
// the committed trajectory is about to end while still moving.
#pragma once

#include "map/occupancy_query.hpp"
#include "traj/kinematic_state.hpp"
#include "traj/polynomial_piece.hpp"

namespace kestrel::tracker {

struct BrakeConfig {
    double brake_accel = 3.5;    // wanted peak deceleration
    double max_accel = 5.0;      // never above this
    double check_step_s = 0.01;  // free-space samples along the brake
};

struct BrakePlan {
    traj::PolynomialPiece piece;
    bool free = false;           // every sample is in free space of `map`
    bool within_limits = false;  // |a| <= max_accel on every sample
    int samples = 0;             // map queries made
    bool ok() const { return free && within_limits; }
};

// Tries the gentle brake first, then harder ones up to max_accel, then longer ones when the
// start acceleration makes the gentle one exceed the limit; returns the first that is free and
// within limits, otherwise the hardest (the caller flies it anyway: stopping is still the best
// answer left, and the report says it was not verified). A fixed number of candidates.
BrakePlan plan_brake(const traj::KinematicState& from, const map::OccupancyQuery& map,
                     const BrakeConfig& config);

}  // namespace kestrel::tracker
