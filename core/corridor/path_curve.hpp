// A path the corridor can be grown along: position over [0, duration()] with a known bound on
// speed, so it can be sampled at a guaranteed spacing. Kinodynamic search paths and grid
// polylines both implement it.
#pragma once

#include <Eigen/Core>

namespace kestrel::corridor {

class PathCurve {
  public:
    virtual double duration() const = 0;
    virtual Eigen::Vector3d position(double t) const = 0;
    // An upper bound on |dp/dt| over the whole curve (so samples dt apart are at most
    // speed_bound() * dt apart).
    virtual double speed_bound() const = 0;

  protected:
    ~PathCurve() = default;
};

}  // namespace kestrel::corridor
