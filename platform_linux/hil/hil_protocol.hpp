// Kestrel's HIL socket protocol (docs/hil.md): what the HIL host and the flight side exchange
// besides MAVLink - the lockstep clock, simulated target detections and depth frames. Every
// message is a frame
//
//   0 'K' | 1 'H' | 2 version (1) | 3 type | 4..7 payload length (u32 LE) | payload | CRC-32 (LE)
//
// with the CRC-32 (IEEE 802.3, reflected, as zlib's crc32) over bytes 0 .. end of payload.
// Numbers are little-endian, doubles IEEE 754. The decoder accepts bytes in any split, and on a
// bad magic, version, length or CRC drops one byte and searches again, so garbage costs only
// the bytes it spans.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "base/time.hpp"
#include "hal/target_cameras.hpp"
#include "map/map_frames.hpp"
#include "platform_linux/common/crc32.hpp"

namespace kestrel::hil {

constexpr std::uint8_t kMagic0 = 'K';
constexpr std::uint8_t kMagic1 = 'H';
constexpr std::uint8_t kVersion = 1;
constexpr std::size_t kHeaderLength = 8;
constexpr std::size_t kCrcLength = 4;
constexpr std::uint32_t kMaxPayload = 4u << 20;  // 4 MiB: a full 1280 x 800 depth image fits

enum class MessageType : std::uint8_t {
    kHello = 1,       // host -> flight, once after connecting
    kTimeStep = 2,    // host -> flight: run the step at t
    kAck = 3,         // flight -> host: the step at t has run
    kDetection = 4,   // host -> flight
    kDepthFrame = 5,  // host -> flight
    kEnd = 6,         // host -> flight: the mission is over
    kStats = 7,       // flight -> host, answering kEnd
};
const char* to_string(MessageType type);

using platform::crc32;  // platform_linux/common/crc32.hpp

struct Hello {
    std::uint16_t version = kVersion;
    std::uint32_t step_us = 5000;   // lockstep period
    std::uint16_t depth_width = 0;  // 0: no depth camera
    std::uint16_t depth_height = 0;
    std::vector<Eigen::Isometry3d> camera_to_body;  // target cameras (optical -> body FLU)
};

struct TimeStep {
    Timestamp t;
    std::uint64_t link_bytes = 0;  // MAVLink bytes the host has written to the pty in total
};

struct Ack {
    Timestamp t;
    std::uint64_t link_bytes = 0;  // MAVLink bytes the flight side has written in total
};

// A depth image; `skip` > 1 sends only the pixels (u, v) with u % skip == 0 and v % skip == 0
// (the ones the map reads), row-major, ceil(width / skip) x ceil(height / skip) values.
struct DepthFrameMessage {
    Timestamp stamp;
    std::uint16_t width = 0;
    std::uint16_t height = 0;
    std::uint8_t skip = 1;
    map::PinholeIntrinsics intrinsics;
    Eigen::Isometry3d camera_to_body = Eigen::Isometry3d::Identity();
    std::vector<std::uint16_t> samples;
    std::size_t expected_samples() const;
};

struct End {
    Timestamp t;
};

struct Stats {
    std::uint64_t frames_received = 0;  // MAVLink frames the flight side's parser accepted
    std::uint64_t crc_errors = 0;
    std::uint64_t frames_dropped = 0;  // the driver's LinkHealth::frames_dropped
    std::uint64_t bytes_read = 0;
    std::uint64_t setpoints_sent = 0;
    std::uint64_t tx_overflows = 0;
    std::uint64_t steps = 0;  // lockstep steps run
    std::uint8_t tracker_state = 0;
};

// A frame, encoded (append_* write one whole frame to the end of `out`).
void append_hello(const Hello& m, std::vector<std::uint8_t>& out);
void append_time_step(const TimeStep& m, std::vector<std::uint8_t>& out);
void append_ack(const Ack& m, std::vector<std::uint8_t>& out);
void append_detection(const hal::TargetDetection& m, std::vector<std::uint8_t>& out);
// Takes the pixels of a full `depth_mm` image (row stride = width) at the given skip.
void append_depth_frame(const DepthFrameMessage& header, const std::uint16_t* depth_mm,
                        std::vector<std::uint8_t>& out);
void append_end(const End& m, std::vector<std::uint8_t>& out);
void append_stats(const Stats& m, std::vector<std::uint8_t>& out);

// One decoded frame: its type and payload.
struct RawMessage {
    MessageType type = MessageType::kHello;
    std::vector<std::uint8_t> payload;
};

// Payload decoders: false when the payload has the wrong length or impossible values.
bool decode(const RawMessage& raw, Hello& out);
bool decode(const RawMessage& raw, TimeStep& out);
bool decode(const RawMessage& raw, Ack& out);
bool decode(const RawMessage& raw, hal::TargetDetection& out);
bool decode(const RawMessage& raw, DepthFrameMessage& out);
bool decode(const RawMessage& raw, End& out);
bool decode(const RawMessage& raw, Stats& out);
// Writes a decoded depth frame's samples into a full width x height image (other pixels 0).
void expand_depth(const DepthFrameMessage& m, std::uint16_t* depth_mm);

struct DecoderCounters {
    std::uint64_t frames = 0;
    std::uint64_t crc_errors = 0;
    std::uint64_t bad_headers = 0;  // bad version, unknown type or a length over kMaxPayload
    std::uint64_t bytes_skipped = 0;
};

class StreamDecoder {
  public:
    void feed(const std::uint8_t* data, std::size_t length);
    // The next complete frame, if one is buffered.
    bool next(RawMessage& out);
    const DecoderCounters& counters() const { return counters_; }
    std::size_t buffered() const { return buffer_.size() - start_; }

  private:
    void skip(std::size_t n);
    std::vector<std::uint8_t> buffer_;
    std::size_t start_ = 0;  // consumed bytes at the front of buffer_
    DecoderCounters counters_;
};

}  // namespace kestrel::hil
