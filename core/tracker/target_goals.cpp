#include "tracker/target_goals.hpp"

#include <algorithm>
#include <cmath>

namespace kestrel::tracker {

Eigen::Vector3d clamp_into(const Eigen::AlignedBox3d& fence, const Eigen::Vector3d& p,
                           double margin) {
    Eigen::Vector3d out = p;
    for (int d = 0; d < 3; ++d) {
        const double lo = fence.min()(d) + margin;
        const double hi = fence.max()(d) - margin;
        if (lo <= hi) out(d) = std::min(std::max(out(d), lo), hi);
    }
    return out;
}

StandoffFuture::StandoffFuture(const predict::TargetPrediction& prediction, Timestamp now,
                               const Eigen::Vector3d& vehicle, const Standoff& standoff,
                               const Eigen::AlignedBox3d& fence)
    : future_(prediction, now), fence_(fence) {
    const Eigen::Vector3d target = future_.position_at(0.0);
    Eigen::Vector2d side = (vehicle - target).head<2>();
    if (side.norm() < 1.0e-3) side = -future_.velocity_at(0.0).head<2>();
    if (side.norm() < 1.0e-3) side = Eigen::Vector2d(-1.0, 0.0);
    side.normalize();
    offset_ << standoff.distance_m * side, standoff.height_m;
}

Eigen::Vector3d StandoffFuture::position_at(double tau) const {
    return clamp_into(fence_, future_.position_at(tau) + offset_, 0.1);
}

Eigen::Vector3d StandoffFuture::velocity_at(double tau) const { return future_.velocity_at(tau); }

PredictedPath::PredictedPath(const predict::TargetPrediction& prediction, Timestamp from,
                             double horizon_s, double height_offset)
    : prediction_(prediction),
      from_(from),
      horizon_s_(std::max(horizon_s, 0.0)),
      height_offset_(height_offset) {
    // A bound on the speed from samples and the acceleration between them.
    constexpr int kSamples = 32;
    double max_speed = 0.0;
    double max_accel = 0.0;
    for (int k = 0; k <= kSamples; ++k) {
        const Timestamp t = from_ + Duration::from_seconds(horizon_s_ * k / kSamples);
        max_speed = std::max(max_speed, prediction_.velocity(t).norm());
        max_accel = std::max(max_accel, prediction_.acceleration(t).norm());
    }
    speed_bound_ = 1.1 * (max_speed + max_accel * horizon_s_ / kSamples) + 1.0e-3;
}

Eigen::Vector3d PredictedPath::position(double t) const {
    const double clamped = std::min(std::max(t, 0.0), horizon_s_);
    Eigen::Vector3d p = prediction_.position(from_ + Duration::from_seconds(clamped));
    p.z() += height_offset_;
    return p;
}

}  // namespace kestrel::tracker
