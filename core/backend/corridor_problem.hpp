// The corridor side of the back-end: input checks, the initial guess (one piece per cube,
// waypoints at the centres of consecutive cubes' overlaps, durations from a speed well under
// v_max) and the splitting procedure (a piece that leaves its cube or breaks a limit is cut in
// two at its middle time, with the new waypoint inside that cube).
#pragma once

#include <Eigen/Geometry>
#include <cstddef>

#include "backend/backend_config.hpp"
#include "backend/backend_status.hpp"
#include "backend/minimum_jerk.hpp"
#include "base/static_vector.hpp"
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

// Fills `layout` with one piece per cube (the corridor must have passed check_inputs).
void initial_guess(const BackendConfig& config, const IVector<Eigen::AlignedBox3d>& corridor,
                   const traj::KinematicState& start, const traj::KinematicState& end,
                   PieceLayout& layout);

// Stretches all durations by one factor alpha >= 1 towards the minimum of J_S + rho_t sum T
// along T -> alpha T (J_S scales as alpha^-5 for boundary states at rest, so alpha =
// (5 J_S / (rho_t sum T))^(1/6)), capped at 10. One extra linear solve.
void stretch_initial_durations(const BackendConfig& config, const traj::KinematicState& start,
                               const traj::KinematicState& end, MinimumJerk& solver,
                               PieceLayout& layout);

// Samples each piece of `trajectory` (whose pieces match `layout`) and flags those leaving their
// cube or exceeding v_max / a_max. Returns the number flagged; `samples` counts the work.
std::size_t mark_pieces_to_split(const traj::TrajectoryView& trajectory,
                                 const BackendConfig& config, PieceLayout& layout, int& samples);

// Splits flagged pieces while capacity lasts; returns the number split.
std::size_t split_marked_pieces(const traj::TrajectoryView& trajectory, PieceLayout& layout);

}  // namespace kestrel::backend
