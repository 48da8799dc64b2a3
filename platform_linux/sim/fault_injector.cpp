#include "platform_linux/sim/fault_injector.hpp"

#include <algorithm>
#include <cmath>

#include "platform_linux/sim/sim_autopilot.hpp"

namespace kestrel::sim {

namespace {
// Separate streams per sensor, so a detection fault does not reshuffle the depth faults.
constexpr std::uint64_t kDetectionSalt = 0xD37EC7;
constexpr std::uint64_t kDepthSalt = 0xDE9750;
}  // namespace

std::uint64_t FaultCounted::get(const std::vector<std::pair<std::string, std::uint64_t>>& list,
                                const std::string& name) {
    for (const auto& [key, value] : list) {
        if (key == name) return value;
    }
    return 0;
}

FaultInjector::FaultInjector(const std::vector<FaultSpec>& faults, std::uint64_t seed)
    : triggered_(faults.size(), false),
      detection_rng_(seed * 0x9E3779B97F4A7C15ULL + kDetectionSalt),
      depth_rng_(seed * 0x9E3779B97F4A7C15ULL + kDepthSalt) {
    for (const FaultSpec& f : faults) report_.faults.push_back(FaultActivity{f, 0, 0});
}

void FaultInjector::step(bool started, double mission_t, Timestamp now, SimAutopilot& autopilot,
                         const std::function<void(Timestamp)>& fail_planner) {
    started_ = started;
    t_ = mission_t;
    if (!started) return;
    for (std::size_t i = 0; i < report_.faults.size(); ++i) {
        FaultActivity& a = report_.faults[i];
        if (triggered_[i] || mission_t < a.spec.start_s) continue;
        const Duration duration = Duration::from_seconds(a.spec.duration_s);
        switch (a.spec.type) {
            case FaultType::kHeartbeatLoss:
                autopilot.simulate_link_loss(duration);
                break;
            case FaultType::kOdometryJump:
                autopilot.simulate_estimator_reset(a.spec.offset);
                break;
            case FaultType::kPlannerFailure:
                if (fail_planner) fail_planner(now + duration);
                break;
            default:
                continue;  // the sensor faults act as data passes
        }
        triggered_[i] = true;
        ++a.acted;
    }
}

void FaultInjector::on_cycle(const tracker::CycleStatus& status) {
    if (started_ && have_state_ && status.state != last_state_) {
        report_.transitions.push_back(
            FaultTransition{t_, last_state_, status.state, status.reason});
    }
    last_state_ = status.state;
    have_state_ = true;
}

void FaultInjector::observe(bool link_connected, double true_speed) {
    if (link_was_connected_ && !link_connected) ++report_.counted.link_losses;
    link_was_connected_ = link_connected;
    if (started_) report_.max_speed_mps = std::max(report_.max_speed_mps, true_speed);
}

bool FaultInjector::filter_detection(hal::TargetDetection& detection) {
    for (std::size_t i = 0; i < report_.faults.size(); ++i) {
        if (!active(i)) continue;
        FaultActivity& a = report_.faults[i];
        switch (a.spec.type) {
            case FaultType::kTargetHidden:
                ++a.acted;
                return false;
            case FaultType::kDetectionDropout:
                if (detection_rng_.uniform01() < a.spec.probability) {
                    ++a.acted;
                    return false;
                }
                break;
            case FaultType::kDetectionOutliers:
                if (detection_rng_.uniform01() < a.spec.rate) {
                    // A wrong detection `distance_m` away in a random direction (uniform on
                    // the sphere), kept in front of the camera.
                    Eigen::Vector3d direction(detection_rng_.normal(), detection_rng_.normal(),
                                              detection_rng_.normal());
                    if (direction.norm() < 1e-9) direction = Eigen::Vector3d::UnitZ();
                    direction.normalize();
                    Eigen::Vector3d moved = detection.position + a.spec.distance_m * direction;
                    if (moved.z() < 0.5) moved.z() = std::fabs(moved.z()) + 0.5;
                    detection.position = moved;
                    ++a.acted;
                }
                break;
            default:
                break;
        }
    }
    return true;
}

bool FaultInjector::drop_depth_frame() {
    for (std::size_t i = 0; i < report_.faults.size(); ++i) {
        if (active(i) && report_.faults[i].spec.type == FaultType::kDepthMissing) {
            ++report_.faults[i].acted;
            return true;
        }
    }
    return false;
}

bool FaultInjector::depth_corruption_active() const {
    for (std::size_t i = 0; i < report_.faults.size(); ++i) {
        if (active(i) && report_.faults[i].spec.type == FaultType::kDepthNan) return true;
    }
    return false;
}

std::uint64_t FaultInjector::corrupt_depth(std::uint16_t* depth_mm, std::size_t count) {
    std::uint64_t total = 0;
    for (std::size_t i = 0; i < report_.faults.size(); ++i) {
        FaultActivity& a = report_.faults[i];
        if (!active(i) || a.spec.type != FaultType::kDepthNan) continue;
        std::uint64_t n = 0;
        for (std::size_t p = 0; p < count; ++p) {
            if (depth_mm[p] == 0) continue;  // off the read grid, or invalid already
            if (depth_rng_.uniform01() < a.spec.share) {
                depth_mm[p] = 0;
                ++n;
            }
        }
        ++a.acted;
        a.readings_invalidated += n;
        total += n;
    }
    return total;
}

}  // namespace kestrel::sim
