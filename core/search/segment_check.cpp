#include "search/segment_check.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "search/polynomial_roots.hpp"

namespace kestrel::search {

double max_speed_on(const Segment& s) {
    const double t_end = s.duration;
    double best = std::max(s.v0.norm(), s.velocity(t_end).norm());
    // v(t) . u(t) with v = v0 + a0 t + j t^2/2 and u = a0 + j t.
    const double c3 = 0.5 * s.jerk.squaredNorm();
    const double c2 = 1.5 * s.jerk.dot(s.a0);
    const double c1 = s.a0.squaredNorm() + s.v0.dot(s.jerk);
    const double c0 = s.v0.dot(s.a0);
    double roots[3];
    const int n = solve_cubic(c3, c2, c1, c0, roots);
    for (int i = 0; i < n; ++i) {
        if (roots[i] > 0.0 && roots[i] < t_end) best = std::max(best, s.velocity(roots[i]).norm());
    }
    return best;
}

double max_accel_on(const Segment& s) {
    return std::max(s.a0.norm(), s.acceleration(s.duration).norm());
}

bool segment_is_free(const map::OccupancyQuery& map, const Segment& segment, double speed_bound,
                     double step, std::uint32_t& checks) {
    const double length_bound = speed_bound * segment.duration;
    const double count = std::ceil(length_bound / step);
    const int n = count < 1.0 ? 1 : static_cast<int>(count);
    const double dt = segment.duration / n;
    const double half = 0.5 * step;
    for (int i = 1; i <= n; ++i) {
        ++checks;
        const Eigen::Vector3d p = segment.position(dt * i);
        if (!map.is_box_free(Eigen::AlignedBox3d(p.array() - half, p.array() + half))) return false;
    }
    return true;
}

bool nearest_free_point(const map::OccupancyQuery& map, const Eigen::Vector3d& p, double step,
                        double radius, Eigen::Vector3d& out) {
    const int reach = static_cast<int>(std::floor(radius / step));
    double best = radius * radius + 1e-12;
    bool found = false;
    for (int k = -reach; k <= reach; ++k) {
        for (int j = -reach; j <= reach; ++j) {
            for (int i = -reach; i <= reach; ++i) {
                const double d2 = step * step * static_cast<double>(i * i + j * j + k * k);
                if (d2 >= best && found) continue;
                if (d2 > best) continue;
                const Eigen::Vector3d q = p + step * Eigen::Vector3d(i, j, k);
                if (!map.is_free(q)) continue;
                best = d2;
                out = q;
                found = true;
            }
        }
    }
    return found;
}

}  // namespace kestrel::search
