// The simulated target cameras: an array of cameras around the body's z axis that detect the
// target's tag when it is inside a camera's field of view, within range and in line of sight
// (no obstacle on the segment camera -> target, per collision.hpp). Exposures are triggered
// together at a fixed rate; a detection is stamped at its exposure and released through poll()
// `latency` later, with Gaussian position noise and a drop-out probability. Deterministic: all
// randomness comes from one seeded kestrel::Rng, drawn in a fixed order.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <deque>

#include "base/rng.hpp"
#include "base/time.hpp"
#include "hal/target_cameras.hpp"
#include "map/map_frames.hpp"
#include "platform_linux/sim/collision.hpp"
#include "platform_linux/sim/world.hpp"

namespace kestrel::sim {

struct SimTargetCamerasConfig {
    static constexpr int kCameras = 3;
    std::array<double, kCameras> yaw_offsets_deg{-60.0, 0.0, 60.0};  // about body z
    Eigen::Vector3d mount_position = Eigen::Vector3d::Zero();        // camera centres, body frame
    double fov_horizontal_deg = 90.0;
    double fov_vertical_deg = 70.0;
    double range_m = 10.0;
    double rate_hz = 20.0;
    Duration latency = Duration::from_ms(30);
    double noise_sigma_m = 0.05;        // per axis, camera frame
    double dropout = 0.0;               // probability a visible detection is lost
    double line_of_sight_radius = 0.0;  // capsule radius of the occlusion test (0 = segment)
    std::uint16_t tag_id = 0;
    std::uint64_t seed = 1;
};

struct SimTargetCamerasCounters {
    std::uint64_t exposures = 0;    // trigger instants (all cameras at once)
    std::uint64_t out_of_view = 0;  // per camera and exposure: outside the FOV or range
    std::uint64_t occluded = 0;
    std::uint64_t dropped = 0;
    std::uint64_t detections = 0;        // created (released later)
    std::uint64_t rejected_updates = 0;  // time going backwards or a non-finite pose
};

class SimTargetCameras final : public hal::TargetCameras {
  public:
    // `world` must outlive the cameras.
    SimTargetCameras(const World& world, const SimTargetCamerasConfig& config);

    // Advances to `now`: exposes all cameras if a trigger is due (vehicle pose and target
    // position are those at `now`) and releases detections whose latency has passed.
    void update(Timestamp now, const map::BodyPose& vehicle, const Eigen::Vector3d& target);

    // Whether camera `id` would see the target (FOV, range, line of sight), ignoring drop-out.
    bool sees(int id, const map::BodyPose& vehicle, const Eigen::Vector3d& target) const;

    std::size_t poll(IVector<hal::TargetDetection>& out) override;
    Result<Eigen::Isometry3d> extrinsic(std::uint8_t camera_id) const override;

    const SimTargetCamerasConfig& config() const { return config_; }
    const SimTargetCamerasCounters& counters() const { return counters_; }
    std::size_t pending() const { return pending_.size() + ready_.size(); }

  private:
    enum class View : std::uint8_t { kVisible, kOutOfView, kOccluded };
    View view(int id, const map::BodyPose& vehicle, const Eigen::Vector3d& target,
              Eigen::Vector3d* in_camera) const;
    void expose(Timestamp now, const map::BodyPose& vehicle, const Eigen::Vector3d& target);

    SimTargetCamerasConfig config_;
    CollisionChecker collision_;
    std::array<Eigen::Isometry3d, SimTargetCamerasConfig::kCameras> camera_to_body_;
    double tan_half_h_ = 0.0;
    double tan_half_v_ = 0.0;
    Duration period_;
    Rng rng_;
    bool started_ = false;
    Timestamp last_update_;
    Timestamp next_exposure_;
    std::deque<hal::TargetDetection> pending_;  // created, latency not yet passed (stamp order)
    std::deque<hal::TargetDetection> ready_;    // released, not yet polled
    SimTargetCamerasCounters counters_;
};

// Optical frame (z forward, x right, y down) of a camera looking along body x rotated by `yaw`
// about body z, placed at `position` -> body FLU.
Eigen::Isometry3d optical_to_body(double yaw_rad, const Eigen::Vector3d& position);

}  // namespace kestrel::sim
