#include "platform_linux/sim/sim_target_cameras.hpp"

#include <algorithm>
#include <cmath>

#include "math/constants.hpp"

namespace kestrel::sim {

namespace {
using kestrel::math::kDegToRad;
}  // namespace

Eigen::Isometry3d optical_to_body(double yaw_rad, const Eigen::Vector3d& position) {
    Eigen::Matrix3d forward;  // columns: optical x, y, z in body FLU
    forward << 0, 0, 1, -1, 0, 0, 0, -1, 0;
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix() * forward;
    t.translation() = position;
    return t;
}

SimTargetCameras::SimTargetCameras(const World& world, const SimTargetCamerasConfig& config)
    : config_(config),
      collision_(world),
      tan_half_h_(std::tan(0.5 * config.fov_horizontal_deg * kDegToRad)),
      tan_half_v_(std::tan(0.5 * config.fov_vertical_deg * kDegToRad)),
      period_(Duration::from_seconds(1.0 / std::max(config.rate_hz, 1e-3))),
      rng_(config.seed) {
    for (int i = 0; i < SimTargetCamerasConfig::kCameras; ++i) {
        camera_to_body_[static_cast<std::size_t>(i)] = optical_to_body(
            config.yaw_offsets_deg[static_cast<std::size_t>(i)] * kDegToRad, config.mount_position);
    }
}

SimTargetCameras::View SimTargetCameras::view(int id, const map::BodyPose& vehicle,
                                              const Eigen::Vector3d& target,
                                              Eigen::Vector3d* in_camera) const {
    const Eigen::Isometry3d camera_to_world = Eigen::Translation3d(vehicle.position) *
                                              vehicle.orientation.normalized() *
                                              camera_to_body_[static_cast<std::size_t>(id)];
    const Eigen::Vector3d p = camera_to_world.inverse() * target;
    *in_camera = p;
    if (!(p.z() > 0.0) || std::fabs(p.x()) > tan_half_h_ * p.z() ||
        std::fabs(p.y()) > tan_half_v_ * p.z() || p.norm() > config_.range_m) {
        return View::kOutOfView;
    }
    if (collision_.line_of_sight_blocked(camera_to_world.translation(), target,
                                         config_.line_of_sight_radius)) {
        return View::kOccluded;
    }
    return View::kVisible;
}

bool SimTargetCameras::sees(int id, const map::BodyPose& vehicle,
                            const Eigen::Vector3d& target) const {
    if (id < 0 || id >= SimTargetCamerasConfig::kCameras) return false;
    Eigen::Vector3d unused;
    return view(id, vehicle, target, &unused) == View::kVisible;
}

void SimTargetCameras::expose(Timestamp now, const map::BodyPose& vehicle,
                              const Eigen::Vector3d& target) {
    ++counters_.exposures;
    for (int id = 0; id < SimTargetCamerasConfig::kCameras; ++id) {
        Eigen::Vector3d p;
        const View v = view(id, vehicle, target, &p);
        if (v == View::kOutOfView) {
            ++counters_.out_of_view;
            continue;
        }
        if (v == View::kOccluded) {
            ++counters_.occluded;
            continue;
        }
        // Draw the same numbers whether or not the detection is dropped, so changing the
        // drop-out probability does not reshuffle the noise.
        const bool drop = rng_.uniform01() < config_.dropout;
        const Eigen::Vector3d noise(rng_.normal(), rng_.normal(), rng_.normal());
        if (drop) {
            ++counters_.dropped;
            continue;
        }
        hal::TargetDetection d;
        d.camera_id = static_cast<std::uint8_t>(id);
        d.stamp = now;
        d.tag_id = config_.tag_id;
        d.position = p + config_.noise_sigma_m * noise;
        pending_.push_back(d);
        ++counters_.detections;
    }
}

void SimTargetCameras::update(Timestamp now, const map::BodyPose& vehicle,
                              const Eigen::Vector3d& target) {
    if ((started_ && now < last_update_) || !vehicle.position.allFinite() ||
        !vehicle.orientation.coeffs().allFinite() || !(vehicle.orientation.norm() > 0.0) ||
        !target.allFinite()) {
        ++counters_.rejected_updates;
        return;
    }
    if (!started_) {
        started_ = true;
        next_exposure_ = now;
    }
    last_update_ = now;
    if (now >= next_exposure_) {
        expose(now, vehicle, target);
        next_exposure_ = next_exposure_ + period_;
        if (next_exposure_ <= now) next_exposure_ = now + period_;  // a long gap: resynchronize
    }
    while (!pending_.empty() && pending_.front().stamp + config_.latency <= now) {
        ready_.push_back(pending_.front());
        pending_.pop_front();
    }
}

std::size_t SimTargetCameras::poll(IVector<hal::TargetDetection>& out) {
    std::size_t appended = 0;
    while (!ready_.empty() && !out.full()) {
        if (!out.push_back(ready_.front())) break;
        ready_.pop_front();
        ++appended;
    }
    return appended;
}

Result<Eigen::Isometry3d> SimTargetCameras::extrinsic(std::uint8_t camera_id) const {
    if (camera_id >= SimTargetCamerasConfig::kCameras) return Status::kNotFound;
    return camera_to_body_[camera_id];
}

}  // namespace kestrel::sim
