// A point on a trajectory up to acceleration: the boundary conditions of the back-end and what
// the tracker hands over when it replans from the trajectory it is flying.
#pragma once

#include <Eigen/Core>

namespace kestrel::traj {

struct KinematicState {
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    Eigen::Vector3d v = Eigen::Vector3d::Zero();
    Eigen::Vector3d a = Eigen::Vector3d::Zero();

    bool all_finite() const { return p.allFinite() && v.allFinite() && a.allFinite(); }
};

}  // namespace kestrel::traj
