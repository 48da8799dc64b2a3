// Constraint penalties sampled along each piece (after Wang et al.'s MINCO / GCOPTER): K + 1
// samples at t_j = j/K T with trapezoid weights w_j = omega_j T/K (omega = 1/2 at the ends, 1
// inside), so the sum approximates the integral over the piece of
//   rho_v l(|v|^2 - v_m^2) + rho_a l(|a|^2 - a_m^2) + rho_c sum_faces l(distance past the face)
// with l(x) = max(x, 0)^3 and the faces those of the piece's cube shrunk by a margin. The partial
// derivatives go to dK/dc of the piece (to be mapped through the minimum-jerk system by
// MinimumJerk::propagate_gradient) and to the explicit dK/dT, which includes the weights' T and
// the chain through the sample times.
#pragma once

#include <Eigen/Geometry>

namespace kestrel::backend {

struct SampledPenaltyWeights {
    double speed = 1.0e4;          // rho_v
    double accel = 1.0e4;          // rho_a
    double corridor = 1.0e5;       // rho_c
    double speed_limit = 4.0;      // v_m
    double accel_limit = 4.5;      // a_m
    double corridor_margin = 0.0;  // the cube is shrunk by this (at most a quarter of a side)
    int samples_per_piece = 8;     // K >= 1
};

struct SampledPenaltyTerms {
    double speed = 0.0;
    double accel = 0.0;
    double corridor = 0.0;
};

// `coeffs` are piece's 6 x 3 row-major coefficients (row k: t^k), `grad_coeffs` the same layout
// (added to), `grad_duration` the explicit dK/dT (added to).
void add_sampled_penalties(const double* coeffs, double duration, const Eigen::AlignedBox3d& cube,
                           const SampledPenaltyWeights& weights, double* grad_coeffs,
                           double& grad_duration, SampledPenaltyTerms& terms);

}  // namespace kestrel::backend
