// Braking trajectories: from the state being flown to rest, with a smooth deceleration profile,
// checked against the map and the limits. The straight brake runs along the current direction
// of travel; the path brake slows down along the committed trajectory instead, for when the
// straight one leaves the curve being flown and is not free. Used for HOLD, for EMERGENCY (the
// committed trajectory collides and no plan exists) and when the committed trajectory is about
// to end while still moving.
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
    int blocked = 0;             // of this brake's samples, those not in free space
    bool ok() const { return free && within_limits; }
};

// Tries the gentle brake first, then harder ones up to max_accel, then longer ones when the
// start acceleration makes the gentle one exceed the limit; returns the first that is free and
// within limits, otherwise the hardest (the caller flies it anyway: stopping is still the best
// answer left, and the report says it was not verified). A fixed number of candidates.
BrakePlan plan_brake(const traj::KinematicState& from, const map::OccupancyQuery& map,
                     const BrakeConfig& config);

// The path brake flies `path` from `from_time` on with its clock slowed smoothly to a stop
// (time warp s(t) with s' falling from 1 to 0 as the straight brake's speed does, s'' = 0 at
// both ends, so the start state is the path's own), as kPathBrakePieces quintics through the
// warped states. Every piece is then sampled against the map and max_accel like any brake. It
// covers half its duration of the path's time: past the path's end it follows `after_end`
// (the brake flown from a moving end) when given, or holds an end at rest; otherwise the path
// must last that long. Same candidate durations as plan_brake; the first that is free and
// within limits is returned, otherwise the hardest (piece_count 0 when the path was too short
// for it).
inline constexpr int kPathBrakePieces = 6;

struct PathBrake {
    traj::PolynomialPiece pieces[kPathBrakePieces];
    int piece_count = 0;
    bool free = false;
    bool within_limits = false;
    int samples = 0;  // map queries made, over every candidate tried
    int blocked = 0;  // of this brake's samples, those not in free space
    bool ok() const { return piece_count > 0 && free && within_limits; }
};

PathBrake plan_path_brake(const traj::TrajectoryView& path, double from_time,
                          const map::OccupancyQuery& map, const BrakeConfig& config,
                          const traj::PolynomialPiece* after_end = nullptr);

// The brake to fly from `from`, which is `flown`'s state at `from_time` when `flown` (the
// trajectory being flown, or empty) is given: the straight brake when it is verified, else the
// path brake along `flown` and the brake after its end when that one is, else, of the two
// unverified, the one with fewer samples outside free space, within limits or not (stopping is
// still the best answer left; the caller reports it as unverified).
struct BrakeChoice {
    BrakePlan straight;
    PathBrake along;        // tried only when the straight brake is not verified
    bool use_path = false;  // fly `along`, else `straight`
    bool verified = false;
    int samples = 0;  // map queries made, over every brake tried
};

BrakeChoice choose_brake(const traj::KinematicState& from, const traj::TrajectoryView& flown,
                         double from_time, const map::OccupancyQuery& map,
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
