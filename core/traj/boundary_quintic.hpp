// The quintic that joins two kinematic states (p, v, a) in a given time: the unique polynomial
// with those six boundary conditions per axis. Used for braking, take-off climbs and hovering.
#pragma once

#include "traj/kinematic_state.hpp"
#include "traj/polynomial_piece.hpp"

namespace kestrel::traj {

// `duration` must be finite and positive.
PolynomialPiece boundary_quintic(const KinematicState& from, const KinematicState& to,
                                 double duration);

}  // namespace kestrel::traj
