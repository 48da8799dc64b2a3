// A target that moves through timed waypoints along a cubic Hermite spline. The tangent at
// waypoint i is (p[i+1] - p[i-1]) / (t[i+1] - t[i-1]) (Catmull-Rom on uneven times); it is zero
// at the first and the last waypoint and at a waypoint equal to a neighbour, which makes that
// waypoint a stop. Before the first waypoint the target waits at it; after the last it stays
// there.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "platform_linux/sim/target_path.hpp"

namespace kestrel::sim {

struct Waypoint {
    double t = 0.0;
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
};

class WaypointTarget final : public TargetPath {
  public:
    // Throws std::invalid_argument unless there is at least one waypoint, every value is
    // finite and the times strictly increase (the scenario parser checks this first).
    explicit WaypointTarget(std::vector<Waypoint> waypoints);

    Eigen::Vector3d position(double t) const override { return eval(t, 0); }
    Eigen::Vector3d velocity(double t) const override { return eval(t, 1); }
    Eigen::Vector3d acceleration(double t) const override { return eval(t, 2); }
    double start_time() const override { return waypoints_.front().t; }
    double end_time() const override { return waypoints_.back().t; }

    const std::vector<Waypoint>& waypoints() const { return waypoints_; }
    // The tangent (velocity) at waypoint i.
    const Eigen::Vector3d& tangent(std::size_t i) const { return tangents_[i]; }

  private:
    Eigen::Vector3d eval(double t, int order) const;

    std::vector<Waypoint> waypoints_;
    std::vector<Eigen::Vector3d> tangents_;
};

}  // namespace kestrel::sim
