#include "tracker/setpoint_stream.hpp"

#include <algorithm>
#include <cmath>

namespace kestrel::tracker {

double wanted_yaw(const TrackerConfig& config, const YawInputs& in, Timestamp now,
                  const traj::KinematicState& s, Timestamp trajectory_end, double current) {
    const bool ready = in.target_ready(now, config.relocate_timeout_s);
    Eigen::Vector3d target = in.last_seen;
    if (in.prediction.has_value()) {
        // Lost: where the prediction last put the target, which is where re-location goes.
        const Timestamp t = ready ? now : in.prediction.clamp_time(now);
        target = in.prediction.position(t);
    }
    const Eigen::Vector3d to_target = target - s.p;
    const bool target_known = in.have_detection;
    if (config.yaw_mode == YawMode::kFaceTarget)
        return target_known ? heading_of(to_target.x(), to_target.y(), current, 0.3) : current;
    const bool slow = s.v.head<2>().norm() < config.yaw_along_speed;
    // Sweep when there is nowhere better to look: holding, or re-locating that has arrived (or
    // whose goal is where the vehicle already is, as when the target walked under it).
    const bool arrived = now >= trajectory_end || to_target.head<2>().norm() < 1.0;
    if (!ready && (in.state == TrackerState::kHold ||
                   (in.state == TrackerState::kRelocating && slow && arrived)))
        return wrap_angle(current + 1.0);
    if (!target_known) return slow ? current : heading_of(s.v.x(), s.v.y(), current, 0.3);
    const double towards_target = heading_of(to_target.x(), to_target.y(), current, 0.3);
    if (slow) return towards_target;
    // Along the trajectory, turned just enough that the target stays inside the camera
    // array's horizontal coverage (the depth camera then still looks roughly ahead).
    // The turn is capped so the direction of travel stays inside the depth camera's view: the
    // map must see where the vehicle goes (the target may then leave the array's coverage).
    const double along = heading_of(s.v.x(), s.v.y(), current, 0.3);
    const double off = wrap_angle(towards_target - along);
    const double excess = std::abs(off) - config.yaw_target_keep_rad;
    if (excess <= 0.0) return along;
    const double turn = std::min(excess, config.yaw_max_off_path_rad);
    return wrap_angle(along + (off > 0.0 ? turn : -turn));
}

}  // namespace kestrel::tracker
