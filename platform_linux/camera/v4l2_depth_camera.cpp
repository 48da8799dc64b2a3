#include "platform_linux/camera/v4l2_depth_camera.hpp"

#include <linux/videodev2.h>

namespace kestrel::camera {

bool V4l2DepthCamera::open() {
    V4l2Format format;
    format.fourcc = V4L2_PIX_FMT_Z16;
    format.width = config_.width;
    format.height = config_.height;
    format.fps = config_.fps;
    format.buffers = config_.buffers;
    return device_.open(config_.device, format);
}

void V4l2DepthCamera::close() {
    held_ = -1;
    device_.close();
}

bool V4l2DepthCamera::poll(map::DepthFrame& out) {
    if (!device_.is_open()) return false;
    V4l2Buffer newest;
    V4l2Buffer buffer;
    for (;;) {
        const CaptureStatus status = device_.dequeue(buffer, 0);
        if (status == CaptureStatus::kError) ++counters_.errors;
        if (status != CaptureStatus::kFrame) break;
        const std::size_t needed = static_cast<std::size_t>(device_.bytes_per_line()) *
                                   static_cast<std::size_t>(device_.height());
        if (buffer.bytes_used < needed) {
            ++counters_.short_frames;
            (void)device_.requeue(buffer.index);
            continue;
        }
        if (newest.index >= 0) {
            ++counters_.skipped;
            (void)device_.requeue(newest.index);
        }
        newest = buffer;
    }
    if (newest.index < 0) return false;
    if (held_ >= 0) (void)device_.requeue(held_);  // the caller's previous frame ends here
    held_ = newest.index;
    ++counters_.frames;
    out.stamp = newest.stamp;
    out.width = device_.width();
    out.height = device_.height();
    out.row_stride = device_.bytes_per_line() / 2;
    out.depth_mm = reinterpret_cast<const std::uint16_t*>(newest.data);
    out.intrinsics = config_.intrinsics;
    out.camera_to_body = config_.camera_to_body;
    return true;
}

}  // namespace kestrel::camera
