#include "backend/spatial_temporal_cost.hpp"

#include <cmath>
#include <limits>

namespace kestrel::backend {

double duration_from_tau(double tau) {
    return tau > 0.0 ? (0.5 * tau + 1.0) * tau + 1.0 : 1.0 / ((0.5 * tau - 1.0) * tau + 1.0);
}

double tau_from_duration(double duration) {
    return duration > 1.0 ? std::sqrt(2.0 * duration - 1.0) - 1.0
                          : 1.0 - std::sqrt(2.0 / duration - 1.0);
}

double duration_derivative(double tau) {
    if (tau > 0.0) return tau + 1.0;
    const double denominator = (0.5 * tau - 1.0) * tau + 1.0;
    return (1.0 - tau) / (denominator * denominator);
}

void SpatialTemporalCost::set_problem(const traj::KinematicState& start,
                                      const traj::KinematicState& end,
                                      const Eigen::AlignedBox3d* piece_boxes, std::size_t pieces) {
    start_ = &start;
    end_ = &end;
    boxes_ = piece_boxes;
    pieces_ = pieces;
}

void SpatialTemporalCost::pack(const Eigen::Vector3d* waypoints, const double* durations,
                               double* x) const {
    const std::size_t w = pieces_ - 1;
    for (std::size_t i = 0; i < w; ++i) {
        for (std::size_t d = 0; d < 3; ++d) x[3 * i + d] = waypoints[i](static_cast<int>(d));
    }
    for (std::size_t i = 0; i < pieces_; ++i) x[3 * w + i] = tau_from_duration(durations[i]);
}

void SpatialTemporalCost::unpack(const double* x, Eigen::Vector3d* waypoints,
                                 double* durations) const {
    const std::size_t w = pieces_ - 1;
    for (std::size_t i = 0; i < w; ++i)
        waypoints[i] = Eigen::Vector3d(x[3 * i], x[3 * i + 1], x[3 * i + 2]);
    for (std::size_t i = 0; i < pieces_; ++i) durations[i] = duration_from_tau(x[3 * w + i]);
}

double SpatialTemporalCost::barrier(Eigen::Vector3d* grad_waypoints) const {
    double sum = 0.0;
    for (std::size_t i = 0; i + 1 < pieces_; ++i) {
        const Eigen::Vector3d& q = buffers_.waypoints[i];
        for (std::size_t j = i; j <= i + 1; ++j) {
            const Eigen::Vector3d below = q - boxes_[j].min();
            const Eigen::Vector3d above = boxes_[j].max() - q;
            if (!(below.minCoeff() > 0.0) || !(above.minCoeff() > 0.0)) {
                return std::numeric_limits<double>::infinity();
            }
            for (int d = 0; d < 3; ++d) {
                sum -= std::log(below(d)) + std::log(above(d));
                grad_waypoints[i](d) -= weights_.barrier * (1.0 / below(d) - 1.0 / above(d));
            }
        }
    }
    return weights_.barrier * sum;
}

double SpatialTemporalCost::penalties(Eigen::Vector3d* grad_waypoints, double* grad_durations,
                                      CostTerms& terms) const {
    const Eigen::Vector3d* q = buffers_.waypoints;
    const double* t = buffers_.durations;
    const std::size_t w = pieces_ - 1;
    // Position of point k = 0..M (0 is the start, M the end); gradients only for interior ones.
    const auto point = [&](std::size_t k) -> const Eigen::Vector3d& {
        return k == 0 ? start_->p : (k == pieces_ ? end_->p : q[k - 1]);
    };
    const auto add_grad = [&](std::size_t k, const Eigen::Vector3d& g) {
        if (k >= 1 && k <= w) grad_waypoints[k - 1] += g;
    };
    const double v_m2 = weights_.speed_limit * weights_.speed_limit;
    const double a_m2 = weights_.accel_limit * weights_.accel_limit;
    for (std::size_t k = 1; k <= w; ++k) {
        // Durations of the pieces before (T_a) and after (T_b) point k.
        const double ta = t[k - 1];
        const double tb = t[k];
        const double s = ta + tb;
        const Eigen::Vector3d& prev = point(k - 1);
        const Eigen::Vector3d& here = point(k);
        const Eigen::Vector3d& next = point(k + 1);

        const Eigen::Vector3d v = (next - prev) / s;
        const double v_excess = v.squaredNorm() - v_m2;
        if (v_excess > 0.0 && weights_.speed > 0.0) {
            terms.speed += weights_.speed * v_excess * v_excess * v_excess;
            // d/dv of rho l(|v|^2 - v_m^2) = rho 3 excess^2 2 v.
            const Eigen::Vector3d dv = weights_.speed * 6.0 * v_excess * v_excess * v;
            add_grad(k + 1, dv / s);
            add_grad(k - 1, -dv / s);
            const double dt = -dv.dot(v) / s;
            grad_durations[k - 1] += dt;
            grad_durations[k] += dt;
        }

        const Eigen::Vector3d forward = (next - here) / tb;
        const Eigen::Vector3d backward = (here - prev) / ta;
        const Eigen::Vector3d a = 2.0 * (forward - backward) / s;
        const double a_excess = a.squaredNorm() - a_m2;
        if (a_excess > 0.0 && weights_.accel > 0.0) {
            terms.accel += weights_.accel * a_excess * a_excess * a_excess;
            const Eigen::Vector3d da = weights_.accel * 6.0 * a_excess * a_excess * a;
            add_grad(k + 1, da * (2.0 / (s * tb)));
            add_grad(k, -da * (2.0 / s) * (1.0 / tb + 1.0 / ta));
            add_grad(k - 1, da * (2.0 / (s * ta)));
            const double common = -da.dot(a) / s;
            grad_durations[k] += common - da.dot(forward) * (2.0 / (s * tb));
            grad_durations[k - 1] += common + da.dot(backward) * (2.0 / (s * ta));
        }
    }
    return terms.speed + terms.accel;
}

double SpatialTemporalCost::evaluate(const double* x, double* gradient) {
    constexpr double kInf = std::numeric_limits<double>::infinity();
    const std::size_t n = dimension();
    if (n == 0) return kInf;
    for (std::size_t i = 0; i < n; ++i) {
        if (!std::isfinite(x[i])) return kInf;
    }
    unpack(x, buffers_.waypoints, buffers_.durations);
    const std::size_t w = pieces_ - 1;
    if (!solver_.solve(*start_, *end_, buffers_.waypoints, buffers_.durations, pieces_))
        return kInf;
    CostTerms terms;
    // The solver writes the smoothness gradient; the explicit terms are added on top.
    terms.smoothness =
        solver_.jerk_energy_gradient(buffers_.grad_waypoints, buffers_.grad_durations);
    terms.barrier = barrier(buffers_.grad_waypoints);
    if (!std::isfinite(terms.barrier)) return kInf;
    terms.time = 0.0;
    for (std::size_t i = 0; i < pieces_; ++i) {
        terms.time += weights_.time * buffers_.durations[i];
        buffers_.grad_durations[i] += weights_.time;
    }
    penalties(buffers_.grad_waypoints, buffers_.grad_durations, terms);
    const double total = terms.total();
    if (!std::isfinite(total)) return kInf;
    for (std::size_t i = 0; i < w; ++i) {
        for (std::size_t d = 0; d < 3; ++d) {
            gradient[3 * i + d] = buffers_.grad_waypoints[i](static_cast<int>(d));
        }
    }
    for (std::size_t i = 0; i < pieces_; ++i) {
        gradient[3 * w + i] = buffers_.grad_durations[i] * duration_derivative(x[3 * w + i]);
    }
    terms_ = terms;
    return total;
}

}  // namespace kestrel::backend
