// Renders a generated world into an occupancy map as if it had been fully observed: the arena
// becomes known free, then every voxel an obstacle touches becomes occupied (the map adds the
// vehicle's inflation itself). Used where the benchmark asks for a fully known map.
#pragma once

#include <cmath>

#include "platform_linux/sim/world.hpp"

namespace kestrel::sim {

// Returns the number of occupied marks written. `Map` provides resolution(), mark_free(box)
// and mark_occupied(point), as map::RollingMap does.
template <typename Map>
int render_world(const World& world, const Eigen::AlignedBox3d& arena, Map& map) {
    map.mark_free(arena);
    // Sampling at half a voxel marks every voxel the obstacle's volume reaches.
    const double step = 0.5 * map.resolution();
    int marks = 0;
    for (const Obstacle& o : world.obstacles()) {
        for (double x = o.center.x() - o.radius; x <= o.center.x() + o.radius + 1e-9; x += step) {
            for (double y = o.center.y() - o.radius; y <= o.center.y() + o.radius + 1e-9;
                 y += step) {
                const double dx = x - o.center.x(), dy = y - o.center.y();
                if (o.shape == ObstacleShape::kCylinder &&
                    std::sqrt(dx * dx + dy * dy) > o.radius + 0.5 * step) {
                    continue;
                }
                for (double z = 0.0; z <= o.height + 1e-9; z += step) {
                    marks += map.mark_occupied(Eigen::Vector3d(x, y, z)) ? 1 : 0;
                }
            }
        }
    }
    return marks;
}

}  // namespace kestrel::sim
