// The simulated target's ground-truth motion as a function of time, whatever produced it:
// timed waypoints (WaypointTarget) or the random human-like generator (SampledTargetPath over
// TargetMotion's samples). Times are seconds of simulation time.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "platform_linux/sim/target_motion.hpp"

namespace kestrel::sim {

class TargetPath {
  public:
    virtual ~TargetPath() = default;
    virtual Eigen::Vector3d position(double t) const = 0;
    virtual Eigen::Vector3d velocity(double t) const = 0;
    virtual Eigen::Vector3d acceleration(double t) const = 0;
    // The span the path is defined on; before it the target waits at the start, after it at
    // the end.
    virtual double start_time() const = 0;
    virtual double end_time() const = 0;
};

// Cubic Hermite value and derivatives on [0, 1] from end values and end slopes, the slopes
// already scaled by the interval length h; `order` 0, 1 or 2 (derivatives w.r.t. s, not t).
Eigen::Vector3d hermite(const Eigen::Vector3d& p0, const Eigen::Vector3d& m0,
                        const Eigen::Vector3d& p1, const Eigen::Vector3d& m1, double s, int order);

// Uniformly spaced samples (position and velocity), interpolated by cubic Hermite pieces:
// C1, and exact for the trapezoid-integrated TargetMotion samples' positions and velocities.
class SampledTargetPath final : public TargetPath {
  public:
    // samples: at least one, equally spaced in t by `step_s` (> 0) from samples[0].t.
    SampledTargetPath(std::vector<TargetSample> samples, double step_s);

    Eigen::Vector3d position(double t) const override { return eval(t, 0); }
    Eigen::Vector3d velocity(double t) const override { return eval(t, 1); }
    Eigen::Vector3d acceleration(double t) const override { return eval(t, 2); }
    double start_time() const override { return samples_.front().t; }
    double end_time() const override { return samples_.back().t; }
    const std::vector<TargetSample>& samples() const { return samples_; }

  private:
    Eigen::Vector3d eval(double t, int order) const;

    std::vector<TargetSample> samples_;
    double step_s_;
};

}  // namespace kestrel::sim
