// A polyline as a PathCurve: the points are visited at a constant nominal speed, so the corridor
// can grow along grid paths (re-locating) as it does along kinodynamic ones.
#pragma once

#include <Eigen/Core>

#include "base/static_vector.hpp"
#include "corridor/path_curve.hpp"

namespace kestrel::corridor {

class PolylinePath final : public PathCurve {
  public:
    // `points` must outlive the path; speed > 0.
    PolylinePath(const IVector<Eigen::Vector3d>& points, double speed);

    double duration() const override { return length_ / speed_; }
    Eigen::Vector3d position(double t) const override;
    double speed_bound() const override { return speed_; }
    double length() const { return length_; }

  private:
    const IVector<Eigen::Vector3d>& points_;
    double speed_;
    double length_ = 0.0;
};

}  // namespace kestrel::corridor
