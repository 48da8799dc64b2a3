// Recorded depth frames: a writer and a replay source behind hal::DepthCamera.
//
// File format (all little-endian, no padding):
//   header, 152 bytes:
//     char[8]   magic "KDEPTH01"
//     uint32    version (1)
//     uint32    width, uint32 height (pixels)
//     uint32    reserved (0)
//     float64   fx, fy, cx, cy (pixels; pixel centres at integer coordinates)
//     float64   camera_to_body, 3 x 4 row-major [R | t] (optical frame -> body FLU, metres)
//   then frames until the end of the file, each 8 + 2 * width * height bytes:
//     int64     stamp (microseconds, monotonic clock)
//     uint16    depth in millimetres, width * height, row-major (0 = no reading)
// A truncated last frame is ignored (a recording cut by a power loss still replays).
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "hal/depth_camera.hpp"

namespace kestrel::camera {

struct DepthFileHeader {
    int width = 0;
    int height = 0;
    map::PinholeIntrinsics intrinsics{};
    Eigen::Isometry3d camera_to_body = Eigen::Isometry3d::Identity();
};

class DepthFileWriter {
  public:
    DepthFileWriter() = default;
    ~DepthFileWriter() { close(); }
    DepthFileWriter(const DepthFileWriter&) = delete;
    DepthFileWriter& operator=(const DepthFileWriter&) = delete;

    bool open(const std::string& path, const DepthFileHeader& header);
    // Writes one frame of the header's size; `row_stride` in elements (0 = width).
    bool write(Timestamp stamp, const std::uint16_t* depth_mm, int row_stride = 0);
    bool close();
    const std::string& error() const { return error_; }

  private:
    std::FILE* file_ = nullptr;
    DepthFileHeader header_;
    std::vector<std::uint8_t> scratch_;
    std::string error_;
};

// Replays a recording: each poll() returns the next frame (in file order) until the end.
class DepthFileSource final : public hal::DepthCamera {
  public:
    DepthFileSource() = default;
    ~DepthFileSource();
    DepthFileSource(const DepthFileSource&) = delete;
    DepthFileSource& operator=(const DepthFileSource&) = delete;

    // Reads and checks the header; allocates the frame buffer. False with error() set.
    bool open(const std::string& path);
    const DepthFileHeader& header() const { return header_; }
    bool at_end() const { return at_end_; }
    const std::string& error() const { return error_; }

    bool poll(map::DepthFrame& out) override;
    Eigen::Isometry3d extrinsic() const override { return header_.camera_to_body; }

  private:
    bool read_header(const std::string& path);

    std::FILE* file_ = nullptr;
    DepthFileHeader header_;
    std::vector<std::uint8_t> raw_;
    std::vector<std::uint16_t> depth_;
    bool at_end_ = false;
    std::string error_;
};

}  // namespace kestrel::camera
