// Checks applied to every plan and, every cycle, to the trajectory being flown: the geofence
// (as a map wrapper, so the corridor and the back-end can never leave it), collisions with the
// newest map, and the minimum distance to the person being followed.
#pragma once

#include <Eigen/Geometry>

#include "map/occupancy_query.hpp"
#include "predict/prediction.hpp"
#include "tracker/committed_trajectory.hpp"
#include "traj/piecewise_trajectory.hpp"

namespace kestrel::tracker {

// Free only where the inner map is free and inside the fence (min / max altitude included).
class FencedMap final : public map::OccupancyQuery {
  public:
    FencedMap(const map::OccupancyQuery& inner, const Eigen::AlignedBox3d& fence)
        : inner_(inner), fence_(fence) {}
    double resolution() const override { return inner_.resolution(); }
    Eigen::AlignedBox3d bounds() const override { return inner_.bounds().intersection(fence_); }
    bool is_free(const Eigen::Vector3d& p) const override {
        return fence_.contains(p) && inner_.is_free(p);
    }
    bool is_box_free(const Eigen::AlignedBox3d& box) const override {
        return fence_.contains(box) && inner_.is_box_free(box);
    }

  private:
    const map::OccupancyQuery& inner_;
    Eigen::AlignedBox3d fence_;
};

// The map seen on a grid twice as coarse, where a point is free only when the cube reaching one
// fine cell out from it on every side is: a grid path over it has that free cube round every
// cell it visits, so a corridor can mostly follow it (a fine-grid path may thread a gap a single
// cell wide that no corridor cube fits; a diagonal step between two coarse cells may still
// pinch).
class CoarseClearanceMap final : public map::OccupancyQuery {
  public:
    explicit CoarseClearanceMap(const map::OccupancyQuery& inner)
        : inner_(inner), half_(inner.resolution()) {}
    double resolution() const override { return 2.0 * half_; }
    Eigen::AlignedBox3d bounds() const override { return inner_.bounds(); }
    bool is_free(const Eigen::Vector3d& p) const override {
        return inner_.is_box_free(Eigen::AlignedBox3d(p.array() - half_, p.array() + half_));
    }
    bool is_box_free(const Eigen::AlignedBox3d& box) const override {
        return inner_.is_box_free(
            Eigen::AlignedBox3d(box.min().array() - half_, box.max().array() + half_));
    }

  private:
    const map::OccupancyQuery& inner_;
    double half_;
};

struct CollisionCheck {
    bool collides = false;
    double time_to_collision_s = 0.0;  // from `from` to the first sample not free
    int samples = 0;
};

// The committed trajectory from `from` to its end, against `map`, `step` apart, at most
// `max_samples` samples (beyond the budget it is not checked: the budget is sized so the whole
// horizon fits, and the check runs again next cycle).
template <std::size_t MaxPieces>
CollisionCheck check_committed(const CommittedTrajectory<MaxPieces>& committed,
                               const map::OccupancyQuery& map, Timestamp from, double step,
                               int max_samples) {
    CollisionCheck check;
    check.samples =
        committed.sample(from, step, max_samples, [&](Timestamp t, const traj::KinematicState& s) {
            if (map.is_free(s.p)) return true;
            check.collides = true;
            check.time_to_collision_s = (t - from).seconds();
            return false;
        });
    return check;
}

// The nearest point to `p` with a free cube of half-size `clear` around it (so a corridor can be
// seeded there), searched on shells 0.5 voxel apart up to `max_radius` in 26 directions each
// (bounded work); false when there is none.
bool find_escape_point(const map::OccupancyQuery& map, const Eigen::Vector3d& p, double max_radius,
                       double clear, Eigen::Vector3d& out);

// Smallest horizontal distance between a trajectory starting at `start` and the predicted
// target at the same times (clamped to the prediction's window), sampled `step` apart.
double min_target_distance(const traj::TrajectoryView& trajectory, Timestamp start,
                           const predict::TargetPrediction& prediction, double step);

}  // namespace kestrel::tracker
