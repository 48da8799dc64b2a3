// The back-end objective J = J_S + J_F + J_D over x = [q_1..q_{M-1} (3 each), tau_1..tau_M]
// (Fast-Tracker Sect. IV-C, after Wang et al. ICRA 2021):
//   J_S  jerk energy of the minimum-jerk trajectory through q with durations T(tau);
//   J_F  -kappa * sum of ln(distance to each face) of the two cubes each waypoint must lie in;
//   J_D  rho_t * sum T plus the speed, acceleration and corridor penalties sampled along every
//        piece (sampled_penalty.hpp; v_m and a_m are the hard limits times
//        penalty_limit_scale).
// All dK/dc go into one buffer mapped to dK/dq, dK/dT by one transposed solve (minimum_jerk.hpp).
// Durations are T = tau^2/2 + tau + 1 for tau > 0 and 1 / (tau^2/2 - tau + 1) otherwise: C2,
// positive and onto (0, inf), so the optimizer is unconstrained. Outside the barrier's domain
// the cost is +inf, which the line search treats as a step too far.
#pragma once

#include <Eigen/Geometry>
#include <cstddef>

#include "backend/minimum_jerk.hpp"
#include "backend/sampled_penalty.hpp"
#include "traj/kinematic_state.hpp"

namespace kestrel::backend {

double duration_from_tau(double tau);
double tau_from_duration(double duration);
double duration_derivative(double tau);  // dT/dtau

struct CostWeights {
    double time = 100.0;   // rho_t
    double barrier = 1.0;  // kappa
    SampledPenaltyWeights penalty;
};

struct CostTerms {
    double smoothness = 0.0;
    double barrier = 0.0;
    double time = 0.0;
    double speed = 0.0;
    double accel = 0.0;
    double corridor = 0.0;
    double total() const { return smoothness + barrier + time + speed + accel + corridor; }
};

// The buffers a cost evaluation works in, pieces entries each (caller-owned).
struct CostBuffers {
    Eigen::Vector3d* waypoints;
    double* durations;
    Eigen::Vector3d* grad_waypoints;
    double* grad_durations;
};

class SpatialTemporalCost {
  public:
    SpatialTemporalCost(MinimumJerk& solver, const CostBuffers& buffers, const CostWeights& weights)
        : solver_(solver), buffers_(buffers), weights_(weights) {}

    // piece_boxes[i] is the cube piece i lives in; waypoint i (between pieces i and i+1) must be
    // inside piece_boxes[i] and piece_boxes[i + 1]. The pointers must outlive the evaluations.
    void set_problem(const traj::KinematicState& start, const traj::KinematicState& end,
                     const Eigen::AlignedBox3d* piece_boxes, std::size_t pieces);

    std::size_t pieces() const { return pieces_; }
    std::size_t dimension() const { return pieces_ == 0 ? 0 : 4 * pieces_ - 3; }

    // x and gradient have dimension() entries. Returns +inf (gradient unspecified) outside the
    // barrier's domain or when the linear solve fails.
    double evaluate(const double* x, double* gradient);
    // The terms of the last finite evaluation.
    const CostTerms& terms() const { return terms_; }

    // x <-> waypoints and durations.
    void pack(const Eigen::Vector3d* waypoints, const double* durations, double* x) const;
    void unpack(const double* x, Eigen::Vector3d* waypoints, double* durations) const;

  private:
    double barrier(Eigen::Vector3d* grad_waypoints) const;
    void penalties(CostTerms& terms);

    MinimumJerk& solver_;
    CostBuffers buffers_;
    CostWeights weights_;
    const traj::KinematicState* start_ = nullptr;
    const traj::KinematicState* end_ = nullptr;
    const Eigen::AlignedBox3d* boxes_ = nullptr;
    std::size_t pieces_ = 0;
    CostTerms terms_;
};

}  // namespace kestrel::backend
