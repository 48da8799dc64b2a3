#include "tracker/plan_checks.hpp"

#include <algorithm>
#include <limits>

namespace kestrel::tracker {

bool find_escape_point(const map::OccupancyQuery& map, const Eigen::Vector3d& p, double max_radius,
                       double clear, Eigen::Vector3d& out) {
    const Eigen::Vector3d half = Eigen::Vector3d::Constant(clear);
    const double step = 0.5 * map.resolution();
    for (double r = step; r <= max_radius + 1e-9; r += step) {
        for (int dx = -1; dx <= 1; ++dx) {
            for (int dy = -1; dy <= 1; ++dy) {
                for (int dz = -1; dz <= 1; ++dz) {
                    if (dx == 0 && dy == 0 && dz == 0) continue;
                    const Eigen::Vector3d candidate =
                        p + r * Eigen::Vector3d(dx, dy, dz).normalized();
                    if (map.is_free(candidate) &&
                        map.is_box_free(Eigen::AlignedBox3d(candidate - half, candidate + half))) {
                        out = candidate;
                        return true;
                    }
                }
            }
        }
    }
    return false;
}

double min_target_distance(const traj::TrajectoryView& trajectory, Timestamp start,
                           const predict::TargetPrediction& prediction, double step) {
    double best = std::numeric_limits<double>::infinity();
    if (!prediction.has_value()) return best;
    trajectory.sample(step, 100000, [&](double t, std::size_t, const traj::KinematicState& s) {
        Timestamp when = start + Duration::from_seconds(t);
        when = prediction.clamp_time(when);
        const Eigen::Vector3d target = prediction.position(when);
        best = std::min(best, (s.p - target).head<2>().norm());
        return true;
    });
    return best;
}

}  // namespace kestrel::tracker
