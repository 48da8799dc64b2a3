// What the planners aim at, derived from the target prediction:
//  - StandoffFuture: the predicted target moved to the stand-off point (a horizontal distance
//    from the person on the side the vehicle is on, at a height above them), inside the fence;
//    the kinodynamic search's goal.
//  - PredictedPath: the predicted target path after the last detection, at the stand-off
//    height, as a PathCurve for path repair while re-locating.
#pragma once

#include <Eigen/Geometry>

#include "base/time.hpp"
#include "corridor/path_curve.hpp"
#include "predict/prediction.hpp"
#include "search/prediction_future.hpp"

namespace kestrel::tracker {

struct Standoff {
    double distance_m = 1.2;
    double height_m = 0.4;
};

// Keeps p inside `fence` shrunk by `margin` on every side (no-op on an axis too thin for it).
Eigen::Vector3d clamp_into(const Eigen::AlignedBox3d& fence, const Eigen::Vector3d& p,
                           double margin);

class StandoffFuture final : public search::TargetFuture {
  public:
    // The stand-off side is fixed for one plan: the horizontal bearing from the target at `now`
    // to `vehicle` (straight behind the target's motion when they coincide).
    StandoffFuture(const predict::TargetPrediction& prediction, Timestamp now,
                   const Eigen::Vector3d& vehicle, const Standoff& standoff,
                   const Eigen::AlignedBox3d& fence);
    Eigen::Vector3d position_at(double tau) const override;
    Eigen::Vector3d velocity_at(double tau) const override;

  private:
    search::PredictionFuture future_;
    Eigen::Vector3d offset_ = Eigen::Vector3d::Zero();
    Eigen::AlignedBox3d fence_;
};

class PredictedPath final : public corridor::PathCurve {
  public:
    PredictedPath(const predict::TargetPrediction& prediction, Timestamp from, double horizon_s,
                  double height_offset);
    double duration() const override { return horizon_s_; }
    Eigen::Vector3d position(double t) const override;
    double speed_bound() const override { return speed_bound_; }

  private:
    const predict::TargetPrediction& prediction_;
    Timestamp from_;
    double horizon_s_;
    double height_offset_;
    double speed_bound_ = 0.0;
};

}  // namespace kestrel::tracker
