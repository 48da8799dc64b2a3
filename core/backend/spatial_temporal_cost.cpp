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

void SpatialTemporalCost::penalties(CostTerms& terms) {
    SampledPenaltyTerms sampled;
    for (std::size_t i = 0; i < pieces_; ++i) {
        add_sampled_penalties(solver_.coefficient_data(i), buffers_.durations[i], boxes_[i],
                              weights_.penalty, solver_.coefficient_gradient(i),
                              buffers_.grad_durations[i], sampled);
    }
    terms.speed = sampled.speed;
    terms.accel = sampled.accel;
    terms.corridor = sampled.corridor;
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
    // Every term's dK/dc and explicit dK/dT first, then one transposed solve maps dK/dc to the
    // waypoints and durations; the barrier and time terms depend on q, T directly.
    solver_.clear_coefficient_gradient();
    for (std::size_t i = 0; i < pieces_; ++i) buffers_.grad_durations[i] = weights_.time;
    terms.smoothness = solver_.add_jerk_energy_partials(buffers_.grad_durations);
    penalties(terms);
    solver_.propagate_gradient(buffers_.grad_waypoints, buffers_.grad_durations);
    terms.barrier = barrier(buffers_.grad_waypoints);
    if (!std::isfinite(terms.barrier)) return kInf;
    terms.time = 0.0;
    for (std::size_t i = 0; i < pieces_; ++i) terms.time += weights_.time * buffers_.durations[i];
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
