// A target camera on V4L2: GREY frames are handed over in place (zero copy, the driver's
// stride); YUYV frames are reduced to their luma into a buffer allocated at open().
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "platform_linux/camera/frame_source.hpp"
#include "platform_linux/camera/v4l2_device.hpp"

namespace kestrel::camera {

enum class PixelFormat : std::uint8_t { kGrey, kYuyv };
const char* to_string(PixelFormat format);

struct V4l2CameraConfig {
    std::string device = "/dev/video0";
    PixelFormat format = PixelFormat::kGrey;
    int width = 640;
    int height = 480;
    int fps = 30;
    int buffers = 4;
};

class V4l2FrameSource final : public FrameSource {
  public:
    explicit V4l2FrameSource(const V4l2CameraConfig& config) : config_(config) {}
    bool open() override;
    CaptureStatus grab(Frame& frame, int timeout_ms) override;
    void close() override;
    const std::string& error() const override { return device_.error(); }
    const V4l2Device& device() const { return device_; }

  private:
    V4l2CameraConfig config_;
    V4l2Device device_;
    int held_ = -1;  // buffer lent to the caller until the next grab
    std::vector<std::uint8_t> grey_;
};

}  // namespace kestrel::camera
