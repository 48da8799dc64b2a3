// Where a camera thread gets its grey frames: a V4L2 device (v4l2_frame_source.hpp) or, in
// tests and replays, frames held in memory (synthetic_frame_source.hpp).
#pragma once

#include <cstdint>
#include <string>

#include "base/time.hpp"
#include "platform_linux/camera/grey_image.hpp"

namespace kestrel::camera {

enum class CaptureStatus : std::uint8_t {
    kFrame,    // `frame` holds a new image
    kTimeout,  // nothing within the timeout; try again
    kEnd,      // the source has no more frames (replays)
    kError,    // the device failed; see FrameSource::error()
};
const char* to_string(CaptureStatus status);

struct Frame {
    GreyImage image;  // valid until the next grab() or close
    Timestamp stamp;  // exposure time on CLOCK_MONOTONIC (the hal::Clock time base)
    std::uint32_t sequence = 0;
};

class FrameSource {
  public:
    virtual ~FrameSource() = default;
    // Opens the device; false with error() set when it cannot.
    virtual bool open() = 0;
    // Waits up to `timeout_ms` for the next frame.
    virtual CaptureStatus grab(Frame& frame, int timeout_ms) = 0;
    virtual void close() = 0;
    // What went wrong last, for humans (empty when nothing did).
    virtual const std::string& error() const = 0;
};

}  // namespace kestrel::camera
