// The corridor side of the back-end: input checks, the initial guesses (one piece per cube,
// waypoints in consecutive cubes' overlaps: a taut string, or where a Hermite curve between the
// boundary states passes them) and the splitting procedure (a piece that leaves its cube or breaks
// a limit is cut in two at its middle time, with the new waypoint inside that cube).
#pragma once

#include <Eigen/Geometry>
#include <cstddef>

#include "backend/backend_config.hpp"
#include "backend/backend_status.hpp"
#include "backend/minimum_jerk.hpp"
#include "base/static_vector.hpp"
#include "corridor/path_curve.hpp"
#include "traj/kinematic_state.hpp"
#include "traj/polynomial_piece.hpp"

namespace kestrel::backend {

// Buffers describing the current pieces; each holds max_pieces entries.
struct PieceLayout {
    Eigen::AlignedBox3d* boxes;  // the cube of each piece
    Eigen::Vector3d* waypoints;  // pieces - 1 interior waypoints
    double* durations;           // pieces durations
    bool* flags;                 // scratch: pieces to split
    std::size_t max_pieces;
    std::size_t pieces = 0;
};

BadInput check_inputs(const BackendConfig& config, const IVector<Eigen::AlignedBox3d>& corridor,
                      const traj::KinematicState& start, const traj::KinematicState& end,
                      std::size_t max_pieces);

// Copies into `out` the cubes the trajectory needs: leading cubes are dropped while the next
// cube already holds the start (and trailing ones while the previous holds the end). A piece kept
// inside a cube the vehicle is already past only forces needless braking: the front end's cubes
// overlap by up to a cube's half-side. The corridor must have passed check_inputs and `out` hold
// its size; returns the number of cubes dropped.
std::size_t trim_corridor(const IVector<Eigen::AlignedBox3d>& corridor,
                          const traj::KinematicState& start, const traj::KinematicState& end,
                          IVector<Eigen::AlignedBox3d>& out);

// Fills `layout` with one piece per cube (the corridor must have passed check_inputs):
// waypoints from the overlap centres pulled towards a taut string, durations from a speed going
// from |v_start| to |v_end|, at least initial_speed_fraction * v_max.
void initial_guess(const BackendConfig& config, const IVector<Eigen::AlignedBox3d>& corridor,
                   const traj::KinematicState& start, const traj::KinematicState& end,
                   PieceLayout& layout);

// The other initial guess: waypoints where the cubic Hermite curve between the boundary states
// (over distance / speed) passes each overlap, durations from its time.
void hermite_initial_guess(const BackendConfig& config,
                           const IVector<Eigen::AlignedBox3d>& corridor,
                           const traj::KinematicState& start, const traj::KinematicState& end,
                           PieceLayout& layout);

// The guess that keeps the front end's timing: waypoints where `path` (a timed, dynamically
// feasible path from the start state to the end state, such as the kinodynamic search's)
// passes each overlap, durations from its time.
void path_initial_guess(const IVector<Eigen::AlignedBox3d>& corridor,
                        const corridor::PathCurve& path, PieceLayout& layout);

// Samples each piece of `trajectory` (whose pieces match `layout`) and flags those leaving their
// cube or exceeding v_max / a_max. Returns the number flagged; `samples` counts the work.
std::size_t mark_pieces_to_split(const traj::TrajectoryView& trajectory,
                                 const BackendConfig& config, PieceLayout& layout, int& samples);

// Splits flagged pieces while capacity lasts; returns the number split.
std::size_t split_marked_pieces(const traj::TrajectoryView& trajectory, PieceLayout& layout);

}  // namespace kestrel::backend
