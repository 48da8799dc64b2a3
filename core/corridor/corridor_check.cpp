#include "corridor/corridor_check.hpp"

#include <algorithm>
#include <cmath>

namespace kestrel::corridor {

CorridorCheck check_corridor(const map::OccupancyQuery& map, const PathCurve& path,
                             const IVector<Eigen::AlignedBox3d>& cubes,
                             const IVector<Meeting>& meetings, double step) {
    CorridorCheck c;
    c.enough_cubes = cubes.size() >= 2 && meetings.size() + 1 == cubes.size();
    c.cubes_free = true;
    for (const Eigen::AlignedBox3d& box : cubes)
        c.cubes_free = c.cubes_free && map.is_box_free(box);
    c.overlaps_valid = c.enough_cubes;
    c.min_overlap_m = cubes.size() >= 2 ? 1.0e9 : 0.0;
    for (std::size_t i = 0; c.enough_cubes && i + 1 < cubes.size(); ++i) {
        const Eigen::AlignedBox3d both = cubes[i].intersection(cubes[i + 1]);
        const double edge = both.isEmpty() ? 0.0 : both.sizes().minCoeff();
        c.min_overlap_m = std::min(c.min_overlap_m, edge);
        c.overlaps_valid = c.overlaps_valid && edge > 0.0 && both.contains(meetings[i].point);
    }
    const double n = std::ceil(path.duration() * path.speed_bound() / step);
    const int count = n < 1.0 ? 1 : static_cast<int>(std::min(n, 1.0e7));
    c.path_contained = !cubes.empty();
    for (int i = 0; i <= count && c.path_contained; ++i) {
        const Eigen::Vector3d p = path.position(path.duration() * i / count);
        bool inside = false;
        for (const Eigen::AlignedBox3d& box : cubes) inside = inside || box.contains(p);
        c.path_contained = inside;
    }
    return c;
}

}  // namespace kestrel::corridor
