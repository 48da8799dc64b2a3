// Yaw for the setpoint stream: face along the trajectory's horizontal velocity (the paper's
// choice: the forward depth camera sees where the vehicle goes, the camera array keeps the
// target in view from any heading) or face the target, within yaw-rate and yaw-acceleration
// limits. A second-order limiter: the rate never changes faster than the acceleration limit,
// and it slows down in time to stop on the wanted heading.
#pragma once

namespace kestrel::tracker {

// Wraps an angle to (-pi, pi].
double wrap_angle(double radians);

// The heading of the horizontal vector (x, y), or `fallback` when it is shorter than min_norm
// (hovering: keep the heading instead of spinning on noise).
double heading_of(double x, double y, double fallback, double min_norm);

class YawPlanner {
  public:
    YawPlanner(double max_rate, double max_accel) : max_rate_(max_rate), max_accel_(max_accel) {}

    void reset(double yaw, double rate = 0.0) {
        yaw_ = wrap_angle(yaw);
        rate_ = rate;
    }
    // Advances by dt > 0 towards `wanted` and returns the new yaw.
    double step(double wanted, double dt);

    double yaw() const { return yaw_; }
    double rate() const { return rate_; }

  private:
    double max_rate_;
    double max_accel_;
    double yaw_ = 0.0;
    double rate_ = 0.0;
};

}  // namespace kestrel::tracker
