// Independent check of a corridor against the map and its path, for tests, benchmarks and the
// validation step: cubes free, consecutive cubes overlapping (positive volume) at their meeting
// points, and every path sample inside the corridor.
#pragma once

#include <Eigen/Geometry>

#include "base/static_vector.hpp"
#include "corridor/corridor.hpp"

namespace kestrel::corridor {

struct CorridorCheck {
    bool enough_cubes = false;    // at least two
    bool cubes_free = false;      // is_box_free for every cube
    bool overlaps_valid = false;  // cube i and i+1 intersect with positive volume around meeting i
    bool path_contained = false;  // every sample (at `step` spacing) lies in some cube
    double min_overlap_m = 0.0;   // smallest edge of any consecutive intersection
    bool ok() const { return enough_cubes && cubes_free && overlaps_valid && path_contained; }
};

CorridorCheck check_corridor(const map::OccupancyQuery& map, const PathCurve& path,
                             const IVector<Eigen::AlignedBox3d>& cubes,
                             const IVector<Meeting>& meetings, double step);

}  // namespace kestrel::corridor
