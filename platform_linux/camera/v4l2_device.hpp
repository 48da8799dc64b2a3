// A V4L2 capture device with memory-mapped streaming buffers, shared by the grey/YUYV target
// cameras and the Z16 depth camera. Timestamps come from the driver (CLOCK_MONOTONIC, the same
// time base as hal::Clock on Linux); buffers stay mapped from open() to close().
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "base/time.hpp"
#include "platform_linux/camera/frame_source.hpp"

namespace kestrel::camera {

struct V4l2Format {
    std::uint32_t fourcc = 0;  // V4L2_PIX_FMT_*
    int width = 640;
    int height = 480;
    int fps = 30;     // requested; the driver may choose another (0 = leave as is)
    int buffers = 4;  // mmap buffers requested
};

// One dequeued buffer, owned by the application until requeue().
struct V4l2Buffer {
    int index = -1;
    const std::uint8_t* data = nullptr;
    std::size_t bytes_used = 0;
    Timestamp stamp;
    std::uint32_t sequence = 0;
};

// "GREY", "YUYV", "Z16 " from a fourcc.
std::string fourcc_name(std::uint32_t fourcc);

class V4l2Device {
  public:
    V4l2Device() = default;
    ~V4l2Device() { close(); }
    V4l2Device(const V4l2Device&) = delete;
    V4l2Device& operator=(const V4l2Device&) = delete;

    // Opens `path`, sets the format, maps the buffers and starts streaming. False with error()
    // naming the device and the cause (missing device, not a capture device, format refused).
    bool open(const std::string& path, const V4l2Format& format);
    // Waits up to `timeout_ms` (0 = do not wait) for a filled buffer.
    CaptureStatus dequeue(V4l2Buffer& buffer, int timeout_ms);
    bool requeue(int index);
    void close();

    bool is_open() const { return fd_ >= 0; }
    int width() const { return width_; }
    int height() const { return height_; }
    int bytes_per_line() const { return bytes_per_line_; }
    const std::string& error() const { return error_; }
    std::uint64_t non_monotonic_stamps() const { return non_monotonic_stamps_; }
    std::uint64_t corrupted_frames() const { return corrupted_frames_; }

  private:
    bool fail(const std::string& what);

    struct Mapping {
        void* start = nullptr;
        std::size_t length = 0;
    };
    int fd_ = -1;
    bool streaming_ = false;
    std::string path_;
    std::vector<Mapping> mappings_;
    int width_ = 0;
    int height_ = 0;
    int bytes_per_line_ = 0;
    std::string error_;
    std::uint64_t non_monotonic_stamps_ = 0;
    std::uint64_t corrupted_frames_ = 0;
};

}  // namespace kestrel::camera
