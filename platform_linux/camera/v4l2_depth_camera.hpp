// The forward depth camera on V4L2: a Z16 stream (16-bit depth in millimetres, as UVC depth
// cameras expose it) behind hal::DepthCamera. poll() is non-blocking and allocation-free: it
// takes every filled buffer the driver has, keeps the newest (lent to the caller until the next
// poll, zero copy) and gives the others straight back. It makes syscalls (poll, ioctl), so call
// it from the sense task, not from a tight inner loop.
#pragma once

#include <Eigen/Geometry>
#include <string>

#include "hal/depth_camera.hpp"
#include "platform_linux/camera/v4l2_device.hpp"

namespace kestrel::camera {

struct V4l2DepthConfig {
    std::string device = "/dev/video2";
    int width = 640;
    int height = 480;
    int fps = 30;
    int buffers = 4;
    map::PinholeIntrinsics intrinsics{};  // of the depth stream (pixel centres at integers)
    Eigen::Isometry3d camera_to_body = Eigen::Isometry3d::Identity();
};

struct DepthCounters {
    std::uint64_t frames = 0;   // handed to the caller
    std::uint64_t skipped = 0;  // older frames replaced by a newer one within one poll
    std::uint64_t short_frames = 0;
    std::uint64_t errors = 0;
};

class V4l2DepthCamera final : public hal::DepthCamera {
  public:
    explicit V4l2DepthCamera(const V4l2DepthConfig& config) : config_(config) {}
    // False with error() set (missing device, no Z16 format, ...).
    bool open();
    void close();
    const std::string& error() const { return device_.error(); }

    bool poll(map::DepthFrame& out) override;
    Eigen::Isometry3d extrinsic() const override { return config_.camera_to_body; }
    const DepthCounters& counters() const { return counters_; }

  private:
    V4l2DepthConfig config_;
    V4l2Device device_;
    int held_ = -1;
    DepthCounters counters_;
};

}  // namespace kestrel::camera
