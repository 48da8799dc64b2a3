// Renders a generated world into an occupancy map as if it had been fully observed: the arena
// becomes known free, then every voxel an obstacle touches becomes occupied (the map adds the
// vehicle's inflation itself). Used where the benchmark asks for a fully known map.
#pragma once

#include <algorithm>
#include <cmath>

#include "platform_linux/sim/world.hpp"

namespace kestrel::sim {

namespace detail {
// Evenly spaced samples from lo to hi, both ends included, at most `step` apart.
template <typename Visit>
void sample_span(double lo, double hi, double step, Visit&& visit) {
    const int n = std::max(1, static_cast<int>(std::ceil((hi - lo) / step)));
    for (int i = 0; i <= n; ++i) visit(lo + (hi - lo) * i / n);
}
}  // namespace detail

// Returns the number of occupied marks written. `Map` provides resolution(), mark_free(box)
// and mark_occupied(point), as map::RollingMap does.
template <typename Map>
int render_world(const World& world, const Eigen::AlignedBox3d& arena, Map& map) {
    map.mark_free(arena);
    // Samples at most half a voxel apart, edges included, reach every voxel the obstacle does.
    const double step = 0.5 * map.resolution();
    int marks = 0;
    for (const Obstacle& o : world.obstacles()) {
        const Eigen::Vector2d half = footprint_half_extent(o);
        detail::sample_span(o.center.x() - half.x(), o.center.x() + half.x(), step, [&](double x) {
            detail::sample_span(
                o.center.y() - half.y(), o.center.y() + half.y(), step, [&](double y) {
                    const double dx = x - o.center.x(), dy = y - o.center.y();
                    // A cylinder's footprint, widened by one sample spacing so its rim is not
                    // missed.
                    if (o.shape == ObstacleShape::kCylinder &&
                        std::sqrt(dx * dx + dy * dy) > o.radius + step) {
                        return;
                    }
                    detail::sample_span(o.z_min, o.z_max, step, [&](double z) {
                        marks += map.mark_occupied(Eigen::Vector3d(x, y, z)) ? 1 : 0;
                    });
                });
        });
    }
    return marks;
}

}  // namespace kestrel::sim
