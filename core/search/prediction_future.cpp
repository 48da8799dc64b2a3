#include "search/prediction_future.hpp"

#include <algorithm>

namespace kestrel::search {

double PredictionFuture::offset(double tau) const {
    const double from = (prediction_.valid_from() - prediction_.reference()).seconds();
    const double until = (prediction_.valid_until() - prediction_.reference()).seconds();
    const double t = (now_ - prediction_.reference()).seconds() + tau;
    return std::clamp(t, from, until > from ? until : from);
}

Eigen::Vector3d PredictionFuture::position_at(double tau) const {
    return prediction_.derivative_at_offset(offset(tau), 0);
}

Eigen::Vector3d PredictionFuture::velocity_at(double tau) const {
    // Past the window the clamped position stands still, so the goal velocity is zero there.
    const double until = (prediction_.valid_until() - prediction_.reference()).seconds();
    const double t = (now_ - prediction_.reference()).seconds() + tau;
    if (t > until) return Eigen::Vector3d::Zero();
    return prediction_.derivative_at_offset(offset(tau), 1);
}

}  // namespace kestrel::search
