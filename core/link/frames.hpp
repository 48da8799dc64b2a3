// The only place where frames of reference change. Inside Kestrel: world ENU (x east, y north,
// z up) and body FLU (x forward, y left, z up). On the MAVLink wire: local NED (x north, y east,
// z down) and body FRD (x forward, y right, z down). Every conversion is its own inverse, so
// each direction is one function pair with a name saying which way it goes.
//
// Quaternions rotate body vectors into the world: q_ned_frd = R(ned<-enu) * q_enu_flu *
// R(flu<-frd). MAVLink stores them as w, x, y, z (q1 = w).
// Yaw: ENU yaw is 0 along east, counter-clockwise positive; NED yaw is 0 along north, clockwise
// positive: yaw_ned = pi/2 - yaw_enu, wrapped to (-pi, pi].
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

namespace kestrel::link {

// World vectors (positions, velocities, accelerations): ENU <-> NED (swap x/y, negate z).
Eigen::Vector3d enu_to_ned(const Eigen::Vector3d& enu);
Eigen::Vector3d ned_to_enu(const Eigen::Vector3d& ned);

// Body vectors (body velocities, angular rates, body accelerations): FLU <-> FRD.
Eigen::Vector3d flu_to_frd(const Eigen::Vector3d& flu);
Eigen::Vector3d frd_to_flu(const Eigen::Vector3d& frd);

// Attitude: body FLU -> world ENU  <->  body FRD -> world NED.
Eigen::Quaterniond enu_flu_to_ned_frd(const Eigen::Quaterniond& q_enu_flu);
Eigen::Quaterniond ned_frd_to_enu_flu(const Eigen::Quaterniond& q_ned_frd);

// Heading, radians, result wrapped to (-pi, pi].
double enu_yaw_to_ned(double yaw_enu);
double ned_yaw_to_enu(double yaw_ned);
// Yaw rate about world up (ENU) <-> about world down (NED).
inline double enu_yaw_rate_to_ned(double rate_enu) { return -rate_enu; }
inline double ned_yaw_rate_to_enu(double rate_ned) { return -rate_ned; }

// MAVLink float quaternions (w, x, y, z) <-> Eigen. A zero or non-finite wire quaternion is
// returned as is; callers validate with is_valid_wire_quaternion().
std::array<float, 4> to_wire_quaternion(const Eigen::Quaterniond& q);
Eigen::Quaterniond from_wire_quaternion(const std::array<float, 4>& wxyz);
// Finite and of unit norm within `tolerance`.
bool is_valid_wire_quaternion(const std::array<float, 4>& wxyz, double tolerance = 1e-3);

}  // namespace kestrel::link
