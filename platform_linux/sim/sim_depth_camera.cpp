#include "platform_linux/sim/sim_depth_camera.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "math/constants.hpp"

namespace kestrel::sim {

namespace {
using kestrel::math::kInf;
}  // namespace

Eigen::Isometry3d SimDepthCameraConfig::default_camera_to_body() {
    Eigen::Matrix3d forward;  // columns: optical x, y, z in body FLU
    forward << 0, 0, 1, -1, 0, 0, 0, -1, 0;
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = forward;
    return t;
}

SimDepthCamera::SimDepthCamera(const World& world, const SimDepthCameraConfig& config)
    : config_(config),
      collision_(world),
      raster_(world),
      ground_z_(world.config().bounds_min.z()),
      period_(Duration::from_seconds(1.0 / std::max(config.rate_hz, 1e-3))) {
    config_.width = std::max(config_.width, 1);
    config_.height = std::max(config_.height, 1);
    config_.pixel_skip = std::max(config_.pixel_skip, 1);
    top_z_ = -kInf;
    for (const Obstacle& o : world.obstacles()) top_z_ = std::max(top_z_, o.z_max);
    for (Buffer& b : buffers_) {
        b.depth.assign(static_cast<std::size_t>(config_.width) * config_.height, 0);
    }
}

DepthRays SimDepthCamera::frame_rays(const map::BodyPose& vehicle,
                                     const Eigen::Vector3d* target) const {
    const Eigen::Isometry3d camera_to_world = Eigen::Translation3d(vehicle.position) *
                                              vehicle.orientation.normalized() *
                                              config_.camera_to_body;
    DepthRays rays;
    rays.rotation = camera_to_world.linear();
    rays.origin = camera_to_world.translation();
    rays.intrinsics = config_.intrinsics;
    rays.width = config_.width;
    rays.height = config_.height;
    rays.pixel_skip = config_.pixel_skip;
    rays.min_range_m = config_.min_range_m;
    rays.max_range_m = config_.max_range_m;
    rays.no_return_mm = static_cast<std::uint16_t>(
        std::clamp(std::lround(config_.no_return_depth_m * 1000.0), 0L, 65535L));
    rays.ground_z = ground_z_;
    rays.top_z = top_z_;
    rays.with_target = config_.render_target && target != nullptr;
    if (rays.with_target) {
        rays.target_xy = target->head<2>();
        rays.target_radius_m = config_.target_radius_m;
        rays.target_z_min =
            config_.target_on_ground ? ground_z_ : target->z() - 0.5 * config_.target_height_m;
        rays.target_z_max = rays.target_z_min + config_.target_height_m;
    }
    return rays;
}

void SimDepthCamera::count(const DepthRayCounts& counts) {
    ++counters_.frames;
    counters_.rays += counts.rays;
    counters_.hits_obstacle += counts.hits_obstacle;
    counters_.hits_ground += counts.hits_ground;
    counters_.hits_target += counts.hits_target;
    counters_.too_near += counts.too_near;
    counters_.no_return += counts.no_return;
}

void SimDepthCamera::render(const map::BodyPose& vehicle, const Eigen::Vector3d* target,
                            std::uint16_t* depth_mm) {
    DepthRayCounts counts;
    raster_.render(frame_rays(vehicle, target), &counts, depth_mm);
    count(counts);
}

void SimDepthCamera::render_per_ray(const map::BodyPose& vehicle, const Eigen::Vector3d* target,
                                    std::uint16_t* depth_mm) {
    DepthRayCounts counts;
    render_depth_per_ray(frame_rays(vehicle, target), collision_, &counts, depth_mm);
    count(counts);
}

bool SimDepthCamera::update(Timestamp now, const map::BodyPose& vehicle,
                            const Eigen::Vector3d& target) {
    if ((started_ && now < last_update_) || !vehicle.position.allFinite() ||
        !vehicle.orientation.coeffs().allFinite() || !(vehicle.orientation.norm() > 0.0) ||
        !target.allFinite()) {
        ++counters_.rejected_updates;
        return false;
    }
    if (!started_) {
        started_ = true;
        next_exposure_ = now;
    }
    last_update_ = now;
    const auto release = [&](bool force) {
        Buffer& p = buffers_[static_cast<std::size_t>(pending_)];
        if (!p.full || (!force && p.stamp + config_.latency > now)) return;
        // The newest released frame replaces an unpolled older one.
        std::swap(ready_, pending_);
        buffers_[static_cast<std::size_t>(pending_)].full = false;
    };
    release(false);
    bool rendered = false;
    if (now >= next_exposure_) {
        release(true);  // latency of a frame period or more: hand the old frame over now
        Buffer& p = buffers_[static_cast<std::size_t>(pending_)];
        render(vehicle, &target, p.depth.data());
        p.stamp = now;
        p.full = true;
        rendered = true;
        next_exposure_ = next_exposure_ + period_;
        if (next_exposure_ <= now) next_exposure_ = now + period_;  // a long gap: resynchronize
        release(false);
    }
    return rendered;
}

bool SimDepthCamera::poll(map::DepthFrame& out) {
    if (!buffers_[static_cast<std::size_t>(ready_)].full) return false;
    std::swap(delivered_, ready_);
    buffers_[static_cast<std::size_t>(ready_)].full = false;
    Buffer& b = buffers_[static_cast<std::size_t>(delivered_)];
    b.full = false;
    out.stamp = b.stamp;
    out.width = config_.width;
    out.height = config_.height;
    out.depth_mm = b.depth.data();
    out.row_stride = config_.width;
    out.intrinsics = config_.intrinsics;
    out.camera_to_body = config_.camera_to_body;
    return true;
}

}  // namespace kestrel::sim
