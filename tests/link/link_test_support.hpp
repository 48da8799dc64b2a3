// Shared helpers of the link tests: a frame collector and message samples with every field set.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "link/mavlink_frame.hpp"
#include "link/mavlink_messages.hpp"
#include "link/mavlink_parser.hpp"

namespace kestrel::link::test {

// Keeps copies of delivered frames (raw bytes included) for later comparison.
struct CollectedFrame {
    Frame frame;
    std::vector<std::uint8_t> bytes;
};

class Collector final : public FrameSink {
  public:
    void on_frame(const Frame& frame) override {
        CollectedFrame c{frame, std::vector<std::uint8_t>(frame.bytes, frame.bytes + frame.length)};
        c.frame.bytes = nullptr;
        frames.push_back(c);
    }
    std::vector<CollectedFrame> frames;
};

// Counts frames without allocating (for NoHeapScope tests).
class CountingSink final : public FrameSink {
  public:
    void on_frame(const Frame& frame) override {
        ++count;
        last_msgid = frame.msgid;
        last_seq = frame.seq;
    }
    std::size_t count = 0;
    std::uint32_t last_msgid = 0;
    std::uint8_t last_seq = 0;
};

inline Heartbeat sample_heartbeat() {
    Heartbeat m;
    m.custom_mode = 0x00060000;
    m.type = 2;
    m.autopilot = 12;
    m.base_mode = 0x81;
    m.system_status = 4;
    m.mavlink_version = 3;
    return m;
}

inline Odometry sample_odometry() {
    Odometry m;
    m.time_usec = 0x0123456789ABCDEFULL;
    m.x = 1.5F;
    m.y = -2.25F;
    m.z = -3.0F;
    m.q = {0.5F, -0.5F, 0.5F, -0.5F};
    m.vx = 0.1F;
    m.vy = 0.2F;
    m.vz = -0.3F;
    m.rollspeed = 0.01F;
    m.pitchspeed = -0.02F;
    m.yawspeed = 0.03F;
    for (std::size_t i = 0; i < Odometry::kCovarianceLength; ++i) {
        m.pose_covariance[i] = static_cast<float>(i) * 0.5F;
        m.velocity_covariance[i] = -static_cast<float>(i) * 0.25F;
    }
    m.frame_id = 1;
    m.child_frame_id = 12;
    m.reset_counter = 7;
    m.estimator_type = 6;
    m.quality = -1;
    return m;
}

// Frames `message` with a fresh encoder (sysid 1, compid 1 unless told) into a byte vector.
template <typename Message>
std::vector<std::uint8_t> frame_bytes(const Message& message, std::uint8_t seq = 0,
                                      std::uint8_t sysid = 1, std::uint8_t compid = 1) {
    FrameEncoder encoder(sysid, compid);
    encoder.set_next_sequence(seq);
    std::uint8_t buffer[kMaxFrameLength];
    const Result<std::size_t> n = encoder.encode(message, buffer, sizeof buffer);
    return std::vector<std::uint8_t>(buffer, buffer + (n.ok() ? n.value() : 0));
}

}  // namespace kestrel::link::test
