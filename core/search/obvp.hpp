// The optimal boundary value problem of the double integrator (paper Sect. IV-A, after Zhou et
// al. 2019): the least J = integral |u|^2 dt + rho T from (p0, v0) to (p1, v1) over the free
// final time T. For a fixed T the optimal u is linear in t and, with d = p1 - p0, per axis
//   J(T) = rho T + 4 (v0^2 + v0 v1 + v1^2) / T - 12 d (v0 + v1) / T^2 + 12 d^2 / T^3,
// so dJ/dT = 0 is the depressed quartic rho T^4 - a T^2 + 2 b T - 3 c = 0, solved in closed form.
#pragma once

#include <Eigen/Core>

namespace kestrel::search {

struct ObvpCost {
    double cost = 0.0;      // J at the optimal time (the OBVP distance D)
    double duration = 0.0;  // the optimal T (0 when start and end states coincide)
};

// rho > 0.
ObvpCost obvp_min_cost(const Eigen::Vector3d& p0, const Eigen::Vector3d& v0,
                       const Eigen::Vector3d& p1, const Eigen::Vector3d& v1, double rho);

// J at a given T > 0 (for tests and for callers with a fixed duration).
double obvp_cost_at(const Eigen::Vector3d& p0, const Eigen::Vector3d& v0, const Eigen::Vector3d& p1,
                    const Eigen::Vector3d& v1, double rho, double t);

// The optimal input u(t) = a0 + jerk t for a fixed T > 0.
struct ObvpInput {
    Eigen::Vector3d a0 = Eigen::Vector3d::Zero();
    Eigen::Vector3d jerk = Eigen::Vector3d::Zero();
};
ObvpInput obvp_input(const Eigen::Vector3d& p0, const Eigen::Vector3d& v0,
                     const Eigen::Vector3d& p1, const Eigen::Vector3d& v1, double t);

}  // namespace kestrel::search
