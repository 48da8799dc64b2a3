#include "platform_linux/sim/waypoint_target.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <stdexcept>
#include <utility>

namespace kestrel::sim {

WaypointTarget::WaypointTarget(std::vector<Waypoint> waypoints) : waypoints_(std::move(waypoints)) {
    if (waypoints_.empty()) throw std::invalid_argument("WaypointTarget: no waypoints");
    for (std::size_t i = 0; i < waypoints_.size(); ++i) {
        if (!std::isfinite(waypoints_[i].t) || !waypoints_[i].position.allFinite()) {
            throw std::invalid_argument("WaypointTarget: non-finite waypoint");
        }
        if (i > 0 && !(waypoints_[i].t > waypoints_[i - 1].t)) {
            throw std::invalid_argument("WaypointTarget: times must strictly increase");
        }
    }
    const std::size_t n = waypoints_.size();
    tangents_.assign(n, Eigen::Vector3d::Zero());
    for (std::size_t i = 1; i + 1 < n; ++i) {
        const Waypoint& prev = waypoints_[i - 1];
        const Waypoint& here = waypoints_[i];
        const Waypoint& next = waypoints_[i + 1];
        if (here.position == prev.position || here.position == next.position) continue;  // stop
        tangents_[i] = (next.position - prev.position) / (next.t - prev.t);
    }
}

Eigen::Vector3d WaypointTarget::eval(double t, int order) const {
    const bool before = !(t > waypoints_.front().t);  // NaN waits at the start
    if (before || t >= waypoints_.back().t) {
        if (order > 0) return Eigen::Vector3d::Zero();
        return before ? waypoints_.front().position : waypoints_.back().position;
    }
    // The segment [i, i+1] holding t.
    const auto upper = std::upper_bound(waypoints_.begin(), waypoints_.end(), t,
                                        [](double x, const Waypoint& w) { return x < w.t; });
    const auto i = static_cast<std::size_t>(std::distance(waypoints_.begin(), upper)) - 1;
    const Waypoint& a = waypoints_[i];
    const Waypoint& b = waypoints_[i + 1];
    const double h = b.t - a.t;
    const Eigen::Vector3d d = hermite(a.position, tangents_[i] * h, b.position,
                                      tangents_[i + 1] * h, (t - a.t) / h, order);
    return order == 0 ? d : Eigen::Vector3d(d / std::pow(h, order));
}

}  // namespace kestrel::sim
