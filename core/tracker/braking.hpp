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
    int samples = 0;             // map queries made, over every candidate tried
    bool ok() const { return free && within_limits; }
};

// Tries the gentle brake first, then harder ones up to max_accel, then longer ones when the
// start acceleration makes the gentle one exceed the limit; returns the first that is free and
// within limits, otherwise the hardest (the caller flies it anyway: stopping is still the best
// answer left, and the report says it was not verified). A fixed number of candidates.
BrakePlan plan_brake(const traj::KinematicState& from, const map::OccupancyQuery& map,
                     const BrakeConfig& config);

// The stop a trajectory that ends moving flies if no later plan comes: the brake from its end,
// or, when that one is not free, from the latest of `points` earlier times spread evenly from
// `first` (the next plan's stitch point, which must come before the stop) up to the end. found
// is false when none of them stops safely. points = 0 tries the end only.
struct SafeStop {
    bool found = false;
    bool at_end = false;  // the brake starts at the trajectory's end
    double time = 0.0;    // where the brake starts, into the trajectory
    BrakePlan brake;      // from the trajectory's state at `time`
    int brakes_tried = 0;
    int samples = 0;  // map queries made, over every brake tried
};

SafeStop find_safe_stop(const traj::TrajectoryView& trajectory, double first, int points,
                        const map::OccupancyQuery& map, const BrakeConfig& config);

}  // namespace kestrel::tracker
