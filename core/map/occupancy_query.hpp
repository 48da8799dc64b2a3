// What planners ask of the map. Search, corridor and trajectory validation depend only on this
// interface, so they can be tested against simple or analytic worlds and run on the rolling
// occupancy map alike. "Free" already includes the vehicle's radius (inflation) and the map's
// policy for unknown space.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace kestrel::map {

class OccupancyQuery {
  public:
    // Cell size in metres; planners step at most this far between collision checks.
    virtual double resolution() const = 0;
    // The region the map describes; everything outside it is not free.
    virtual Eigen::AlignedBox3d bounds() const = 0;
    // True when a vehicle centred at `p` would be collision-free.
    virtual bool is_free(const Eigen::Vector3d& p) const = 0;
    // True when every point of `box` is free in the sense of is_free().
    virtual bool is_box_free(const Eigen::AlignedBox3d& box) const = 0;

  protected:
    ~OccupancyQuery() = default;
};

}  // namespace kestrel::map
