// A frame source over images held in memory, for tests and replays: frames are returned in the
// order added, each with its own timestamp, then kEnd (or from the start again with `loop`).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "platform_linux/camera/frame_source.hpp"

namespace kestrel::camera {

class SyntheticFrameSource final : public FrameSource {
  public:
    explicit SyntheticFrameSource(bool loop = false) : loop_(loop) {}

    // Copies the image (tightly packed, stride = width).
    void add_frame(const GreyImage& image, Timestamp stamp);
    std::size_t frame_count() const { return frames_.size(); }

    bool open() override;
    CaptureStatus grab(Frame& frame, int timeout_ms) override;
    void close() override { opened_ = false; }
    const std::string& error() const override { return error_; }

  private:
    struct Stored {
        int width = 0;
        int height = 0;
        Timestamp stamp;
        std::vector<std::uint8_t> pixels;
    };
    std::vector<Stored> frames_;
    std::size_t next_ = 0;
    std::uint32_t sequence_ = 0;
    Timestamp time_offset_;  // added on every loop so timestamps keep increasing
    bool loop_ = false;
    bool opened_ = false;
    std::string error_;
};

}  // namespace kestrel::camera
