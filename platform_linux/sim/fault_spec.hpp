// Fault injection: the `faults` section of a scenario (docs/faults.md). Each fault acts during
// a window of mission time [start_s, start_s + duration_s) (mission time starts when the
// tracker is airborne); one-shot faults (odometry_jump) act once at start_s.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace kestrel::sim {

enum class FaultType : std::uint8_t {
    kDetectionDropout,   // each detection lost with `probability`
    kDetectionOutliers,  // a share `rate` of detections moved `distance_m` away
    kTargetHidden,       // no detections at all (as if behind obstacles)
    kDepthMissing,       // no depth frames
    kDepthNan,           // a share `share` of each frame's readings invalid (NaN -> 0 mm)
    kHeartbeatLoss,      // the autopilot goes silent: no state, no heartbeat
    kOdometryJump,       // an estimator reset: the reported position jumps by `offset`
    kPlannerFailure,     // every planning cycle fails as if no plan were found
    kUartCorruption,     // HIL only: bytes flipped / lost on the pty, both directions
    kCount
};
const char* to_string(FaultType type);  // the scenario's spelling, e.g. "detection_dropout"

struct FaultSpec {
    FaultType type = FaultType::kDetectionDropout;
    double start_s = 0.0;
    double duration_s = 0.0;                           // 0 for odometry_jump
    double probability = 0.0;                          // detection_dropout
    double rate = 0.0;                                 // detection_outliers
    double distance_m = 0.0;                           // detection_outliers
    double share = 0.0;                                // depth_nan
    Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // odometry_jump
    double byte_error_rate = 0.0;                      // uart_corruption
    double byte_loss_rate = 0.0;                       // uart_corruption

    double end_s() const { return start_s + duration_s; }
    bool active(double mission_t) const { return mission_t >= start_s && mission_t < end_s(); }
};

// Warnings for faults the simulator cannot apply (uart_corruption: HIL only), each naming the
// fault ("faults[2] (uart_corruption): ...").
std::vector<std::string> sim_ignored_fault_warnings(const std::vector<FaultSpec>& faults);

}  // namespace kestrel::sim
