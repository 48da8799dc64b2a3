// Test support for the sensing tests: a level body pose (yaw only) at a position.
#pragma once

#include <Eigen/Geometry>

#include "map/map_frames.hpp"

namespace kestrel::sim {

inline map::BodyPose level_pose(double x, double y, double z, double yaw = 0.0) {
    map::BodyPose p;
    p.position = Eigen::Vector3d(x, y, z);
    p.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
    return p;
}

}  // namespace kestrel::sim
