#include "platform_linux/camera/synthetic_frame_source.hpp"

#include <cstring>

namespace kestrel::camera {

const char* to_string(CaptureStatus status) {
    switch (status) {
        case CaptureStatus::kFrame:
            return "frame";
        case CaptureStatus::kTimeout:
            return "timeout";
        case CaptureStatus::kEnd:
            return "end";
        case CaptureStatus::kError:
            return "error";
    }
    return "unknown";
}

void SyntheticFrameSource::add_frame(const GreyImage& image, Timestamp stamp) {
    Stored stored;
    stored.width = image.width;
    stored.height = image.height;
    stored.stamp = stamp;
    stored.pixels.resize(static_cast<std::size_t>(image.width * image.height));
    for (int row = 0; row < image.height; ++row) {
        std::memcpy(stored.pixels.data() + static_cast<std::size_t>(row * image.width),
                    image.pixels + static_cast<std::ptrdiff_t>(row) * image.stride,
                    static_cast<std::size_t>(image.width));
    }
    frames_.push_back(std::move(stored));
}

bool SyntheticFrameSource::open() {
    if (frames_.empty()) {
        error_ = "synthetic frame source: no frames added";
        return false;
    }
    error_.clear();
    opened_ = true;
    next_ = 0;
    return true;
}

CaptureStatus SyntheticFrameSource::grab(Frame& frame, int /*timeout_ms*/) {
    if (!opened_) {
        error_ = "synthetic frame source: grab before open";
        return CaptureStatus::kError;
    }
    if (next_ >= frames_.size()) {
        if (!loop_) return CaptureStatus::kEnd;
        const Duration span = frames_.back().stamp - frames_.front().stamp;
        time_offset_ = time_offset_ + span + Duration::from_ms(1);
        next_ = 0;
    }
    const Stored& stored = frames_[next_++];
    frame.image = GreyImage{stored.width, stored.height, stored.width, stored.pixels.data()};
    frame.stamp = stored.stamp + Duration::from_us(time_offset_.us());
    frame.sequence = sequence_++;
    return CaptureStatus::kFrame;
}

}  // namespace kestrel::camera
