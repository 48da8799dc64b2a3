#include "backend/sampled_penalty.hpp"

#include <algorithm>

namespace kestrel::backend {

namespace {

using RowCoefficients = Eigen::Matrix<double, 6, 3, Eigen::RowMajor>;
using Basis = Eigen::Matrix<double, 1, 6>;

// l(x) = max(x, 0)^3 and its derivative; callers only use them for x > 0.
double cube_of(double x) { return x * x * x; }
double cube_slope(double x) { return 3.0 * x * x; }

}  // namespace

void add_sampled_penalties(const double* coeffs, double duration, const Eigen::AlignedBox3d& cube,
                           const SampledPenaltyWeights& weights, double* grad_coeffs,
                           double& grad_duration, SampledPenaltyTerms& terms) {
    const Eigen::Map<const RowCoefficients> c(coeffs);
    Eigen::Map<RowCoefficients> gc(grad_coeffs);
    const int k_samples = std::max(1, weights.samples_per_piece);
    const double inv_k = 1.0 / static_cast<double>(k_samples);
    const double v_m2 = weights.speed_limit * weights.speed_limit;
    const double a_m2 = weights.accel_limit * weights.accel_limit;
    const Eigen::Vector3d margin =
        (0.25 * cube.sizes()).cwiseMin(Eigen::Vector3d::Constant(weights.corridor_margin));
    const Eigen::Vector3d lo = cube.min() + margin;
    const Eigen::Vector3d hi = cube.max() - margin;
    const bool use_speed = weights.speed > 0.0;
    const bool use_accel = weights.accel > 0.0;
    const bool use_corridor = weights.corridor > 0.0;

    for (int j = 0; j <= k_samples; ++j) {
        const double share = static_cast<double>(j) * inv_k;  // dt_j / dT
        const double t = share * duration;
        const double omega = (j == 0 || j == k_samples) ? 0.5 : 1.0;
        const double weight = omega * inv_k * duration;
        const double t2 = t * t;
        const double t3 = t2 * t;
        const double t4 = t3 * t;
        const double t5 = t4 * t;
        Basis b0, b1, b2, b3;
        b0 << 1.0, t, t2, t3, t4, t5;
        b1 << 0.0, 1.0, 2.0 * t, 3.0 * t2, 4.0 * t3, 5.0 * t4;
        b2 << 0.0, 0.0, 2.0, 6.0 * t, 12.0 * t2, 20.0 * t3;
        b3 << 0.0, 0.0, 0.0, 6.0, 24.0 * t, 60.0 * t2;
        const Eigen::RowVector3d p = b0 * c;
        const Eigen::RowVector3d v = b1 * c;
        const Eigen::RowVector3d a = b2 * c;

        // Penalty L of this sample and its partials with respect to p, v, a.
        double value = 0.0;
        Eigen::RowVector3d dp = Eigen::RowVector3d::Zero();
        Eigen::RowVector3d dv = Eigen::RowVector3d::Zero();
        Eigen::RowVector3d da = Eigen::RowVector3d::Zero();
        bool active = false;
        const double v_excess = v.squaredNorm() - v_m2;
        if (use_speed && v_excess > 0.0) {
            const double l = weights.speed * cube_of(v_excess);
            terms.speed += weight * l;
            value += l;
            dv = (2.0 * weights.speed * cube_slope(v_excess)) * v;
            active = true;
        }
        const double a_excess = a.squaredNorm() - a_m2;
        if (use_accel && a_excess > 0.0) {
            const double l = weights.accel * cube_of(a_excess);
            terms.accel += weight * l;
            value += l;
            da = (2.0 * weights.accel * cube_slope(a_excess)) * a;
            active = true;
        }
        if (use_corridor) {
            for (int d = 0; d < 3; ++d) {
                const double above = p(d) - hi(d);
                const double below = lo(d) - p(d);
                const double past = std::max(above, below);  // at most one face is passed
                if (!(past > 0.0)) continue;
                const double l = weights.corridor * cube_of(past);
                terms.corridor += weight * l;
                value += l;
                dp(d) += (above > 0.0 ? 1.0 : -1.0) * weights.corridor * cube_slope(past);
                active = true;
            }
        }
        if (!active) continue;
        gc.noalias() += weight * (b0.transpose() * dp + b1.transpose() * dv + b2.transpose() * da);
        const Eigen::RowVector3d jerk = b3 * c;
        // d/dT of weight * L(t_j): weight / T * L plus weight * dL/dt * dt_j/dT.
        grad_duration +=
            omega * inv_k * value + weight * share * (dp.dot(v) + dv.dot(a) + da.dot(jerk));
    }
}

}  // namespace kestrel::backend
