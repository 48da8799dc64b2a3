#include "tracker/yaw_planner.hpp"

#include <algorithm>
#include <cmath>

#include "math/constants.hpp"

namespace kestrel::tracker {

namespace {
using kestrel::math::kPi;
}

double wrap_angle(double radians) {
    if (!std::isfinite(radians)) return 0.0;
    double a = std::fmod(radians + kPi, 2.0 * kPi);
    if (a <= 0.0) a += 2.0 * kPi;
    return a - kPi;
}

double heading_of(double x, double y, double fallback, double min_norm) {
    if (!std::isfinite(x) || !std::isfinite(y) || std::hypot(x, y) < min_norm) return fallback;
    return std::atan2(y, x);
}

namespace {

// Distance covered while braking from `speed` to rest at `decel_step` per step of `dt`.
double braking_distance(double speed, double decel_step, double dt) {
    if (speed <= 0.0) return 0.0;
    const double steps = std::floor(speed / decel_step);
    return dt * (steps * speed - decel_step * steps * (steps + 1.0) / 2.0);
}

}  // namespace

double YawPlanner::step(double wanted, double dt) {
    if (!(dt > 0.0) || !std::isfinite(wanted)) return yaw_;
    const double error = wrap_angle(wanted - yaw_);
    // Work in the direction of the error: speed > 0 closes it.
    const double direction = error < 0.0 ? -1.0 : 1.0;
    const double remaining = std::fabs(error);
    const double speed = direction * rate_;
    const double change = max_accel_ * dt;
    const double lo = std::max(speed - change, -max_rate_);
    const double hi = std::min(speed + change, max_rate_);
    // The fastest speed this step from which the discrete brake still stops on the heading.
    const auto can_stop = [&](double v) {
        return v * dt + braking_distance(v, change, dt) <= remaining;
    };
    double chosen = lo;
    if (can_stop(hi)) {
        chosen = hi;
    } else if (can_stop(lo)) {
        double a = lo, b = hi;  // can_stop(a) holds, can_stop(b) does not
        for (int i = 0; i < 48; ++i) {
            const double mid = 0.5 * (a + b);
            (can_stop(mid) ? a : b) = mid;
        }
        chosen = a;
    }
    rate_ = direction * chosen;
    yaw_ = wrap_angle(yaw_ + rate_ * dt);
    return yaw_;
}

}  // namespace kestrel::tracker
