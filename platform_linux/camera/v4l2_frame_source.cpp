#include "platform_linux/camera/v4l2_frame_source.hpp"

#include <linux/videodev2.h>

namespace kestrel::camera {

const char* to_string(PixelFormat format) {
    switch (format) {
        case PixelFormat::kGrey:
            return "grey";
        case PixelFormat::kYuyv:
            return "yuyv";
    }
    return "unknown";
}

bool V4l2FrameSource::open() {
    V4l2Format format;
    format.fourcc = config_.format == PixelFormat::kYuyv ? V4L2_PIX_FMT_YUYV : V4L2_PIX_FMT_GREY;
    format.width = config_.width;
    format.height = config_.height;
    format.fps = config_.fps;
    format.buffers = config_.buffers;
    if (!device_.open(config_.device, format)) return false;
    if (config_.format == PixelFormat::kYuyv) {
        grey_.assign(static_cast<std::size_t>(device_.width() * device_.height()), 0);
    }
    return true;
}

CaptureStatus V4l2FrameSource::grab(Frame& frame, int timeout_ms) {
    if (held_ >= 0) {
        (void)device_.requeue(held_);
        held_ = -1;
    }
    V4l2Buffer buffer;
    const CaptureStatus status = device_.dequeue(buffer, timeout_ms);
    if (status != CaptureStatus::kFrame) return status;
    const int width = device_.width();
    const int height = device_.height();
    const int stride = device_.bytes_per_line();
    const bool yuyv = config_.format == PixelFormat::kYuyv;
    const std::size_t needed = static_cast<std::size_t>(stride) * static_cast<std::size_t>(height);
    if (buffer.bytes_used < needed) {  // short frame: drop it
        (void)device_.requeue(buffer.index);
        return CaptureStatus::kTimeout;
    }
    if (yuyv) {
        yuyv_to_grey(buffer.data, stride, width, height, grey_.data(), width);
        (void)device_.requeue(buffer.index);
        frame.image = GreyImage{width, height, width, grey_.data()};
    } else {
        held_ = buffer.index;
        frame.image = GreyImage{width, height, stride, buffer.data};
    }
    frame.stamp = buffer.stamp;
    frame.sequence = buffer.sequence;
    return CaptureStatus::kFrame;
}

void V4l2FrameSource::close() {
    held_ = -1;
    device_.close();
}

}  // namespace kestrel::camera
