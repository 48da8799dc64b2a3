#include "platform_linux/hil/hil_protocol.hpp"

#include <cstring>

#include "platform_linux/common/byte_codec.hpp"

namespace kestrel::hil {

namespace {

using platform::ByteReader;
using platform::ByteWriter;

// Starts a frame at the end of `out`; finish() writes its length and CRC.
std::size_t begin_frame(MessageType type, std::vector<std::uint8_t>& out) {
    const std::size_t at = out.size();
    out.push_back(kMagic0);
    out.push_back(kMagic1);
    out.push_back(kVersion);
    out.push_back(static_cast<std::uint8_t>(type));
    out.insert(out.end(), 4, 0);
    return at;
}

void finish_frame(std::size_t at, std::vector<std::uint8_t>& out) {
    const auto length = static_cast<std::uint32_t>(out.size() - at - kHeaderLength);
    std::memcpy(out.data() + at + 4, &length, 4);
    const std::uint32_t crc = crc32(out.data() + at, out.size() - at);
    ByteWriter(out).u32(crc);
}

bool known_type(std::uint8_t type) {
    return type >= static_cast<std::uint8_t>(MessageType::kHello) &&
           type <= static_cast<std::uint8_t>(MessageType::kStats);
}

std::size_t samples_along(std::uint16_t n, std::uint8_t skip) {
    return (static_cast<std::size_t>(n) + skip - 1) / skip;
}

}  // namespace

const char* to_string(MessageType type) {
    switch (type) {
        case MessageType::kHello:
            return "HELLO";
        case MessageType::kTimeStep:
            return "TIME_STEP";
        case MessageType::kAck:
            return "ACK";
        case MessageType::kDetection:
            return "DETECTION";
        case MessageType::kDepthFrame:
            return "DEPTH_FRAME";
        case MessageType::kEnd:
            return "END";
        case MessageType::kStats:
            return "STATS";
    }
    return "?";
}

std::size_t DepthFrameMessage::expected_samples() const {
    if (skip == 0) return 0;
    return samples_along(width, skip) * samples_along(height, skip);
}

void append_hello(const Hello& m, std::vector<std::uint8_t>& out) {
    const std::size_t at = begin_frame(MessageType::kHello, out);
    ByteWriter w(out);
    w.u16(m.version);
    w.u32(m.step_us);
    w.u16(m.depth_width);
    w.u16(m.depth_height);
    w.u8(static_cast<std::uint8_t>(m.camera_to_body.size()));
    for (const Eigen::Isometry3d& p : m.camera_to_body) w.pose(p);
    finish_frame(at, out);
}

void append_time_step(const TimeStep& m, std::vector<std::uint8_t>& out) {
    const std::size_t at = begin_frame(MessageType::kTimeStep, out);
    ByteWriter w(out);
    w.i64(m.t.us());
    w.u64(m.link_bytes);
    finish_frame(at, out);
}

void append_ack(const Ack& m, std::vector<std::uint8_t>& out) {
    const std::size_t at = begin_frame(MessageType::kAck, out);
    ByteWriter w(out);
    w.i64(m.t.us());
    w.u64(m.link_bytes);
    finish_frame(at, out);
}

void append_detection(const hal::TargetDetection& m, std::vector<std::uint8_t>& out) {
    const std::size_t at = begin_frame(MessageType::kDetection, out);
    ByteWriter w(out);
    w.u8(m.camera_id);
    w.u16(m.tag_id);
    w.i64(m.stamp.us());
    w.vec3(m.position);
    w.quat(m.orientation);
    finish_frame(at, out);
}

void append_depth_frame(const DepthFrameMessage& h, const std::uint16_t* depth_mm,
                        std::vector<std::uint8_t>& out) {
    const std::size_t at = begin_frame(MessageType::kDepthFrame, out);
    ByteWriter w(out);
    const std::uint8_t skip = h.skip == 0 ? 1 : h.skip;
    w.i64(h.stamp.us());
    w.u16(h.width);
    w.u16(h.height);
    w.u8(skip);
    w.f64(h.intrinsics.fx);
    w.f64(h.intrinsics.fy);
    w.f64(h.intrinsics.cx);
    w.f64(h.intrinsics.cy);
    w.pose(h.camera_to_body);
    for (std::size_t v = 0; v < h.height; v += skip) {
        for (std::size_t u = 0; u < h.width; u += skip) w.u16(depth_mm[v * h.width + u]);
    }
    finish_frame(at, out);
}

void append_end(const End& m, std::vector<std::uint8_t>& out) {
    const std::size_t at = begin_frame(MessageType::kEnd, out);
    ByteWriter(out).i64(m.t.us());
    finish_frame(at, out);
}

void append_stats(const Stats& m, std::vector<std::uint8_t>& out) {
    const std::size_t at = begin_frame(MessageType::kStats, out);
    ByteWriter w(out);
    w.u64(m.frames_received);
    w.u64(m.crc_errors);
    w.u64(m.frames_dropped);
    w.u64(m.bytes_read);
    w.u64(m.setpoints_sent);
    w.u64(m.tx_overflows);
    w.u64(m.steps);
    w.u8(m.tracker_state);
    finish_frame(at, out);
}

bool decode(const RawMessage& raw, Hello& out) {
    if (raw.type != MessageType::kHello) return false;
    ByteReader r(raw.payload.data(), raw.payload.size());
    out.version = r.u16();
    out.step_us = r.u32();
    out.depth_width = r.u16();
    out.depth_height = r.u16();
    const std::uint8_t cameras = r.u8();
    out.camera_to_body.clear();
    for (std::uint8_t i = 0; i < cameras && !r.failed(); ++i)
        out.camera_to_body.push_back(r.pose());
    return !r.failed() && r.at_end() && out.step_us > 0;
}

bool decode(const RawMessage& raw, TimeStep& out) {
    if (raw.type != MessageType::kTimeStep) return false;
    ByteReader r(raw.payload.data(), raw.payload.size());
    out.t = Timestamp::from_us(r.i64());
    out.link_bytes = r.u64();
    return !r.failed() && r.at_end();
}

bool decode(const RawMessage& raw, Ack& out) {
    if (raw.type != MessageType::kAck) return false;
    ByteReader r(raw.payload.data(), raw.payload.size());
    out.t = Timestamp::from_us(r.i64());
    out.link_bytes = r.u64();
    return !r.failed() && r.at_end();
}

bool decode(const RawMessage& raw, hal::TargetDetection& out) {
    if (raw.type != MessageType::kDetection) return false;
    ByteReader r(raw.payload.data(), raw.payload.size());
    out.camera_id = r.u8();
    out.tag_id = r.u16();
    out.stamp = Timestamp::from_us(r.i64());
    out.position = r.vec3();
    out.orientation = r.quat();
    return !r.failed() && r.at_end();  // finiteness is the tracker's to check (it counts rejects)
}

bool decode(const RawMessage& raw, DepthFrameMessage& out) {
    if (raw.type != MessageType::kDepthFrame) return false;
    ByteReader r(raw.payload.data(), raw.payload.size());
    out.stamp = Timestamp::from_us(r.i64());
    out.width = r.u16();
    out.height = r.u16();
    out.skip = r.u8();
    out.intrinsics.fx = r.f64();
    out.intrinsics.fy = r.f64();
    out.intrinsics.cx = r.f64();
    out.intrinsics.cy = r.f64();
    out.camera_to_body = r.pose();
    if (!!r.failed() || out.skip == 0 || r.remaining() != 2 * out.expected_samples()) return false;
    out.samples.resize(out.expected_samples());
    const std::uint8_t* data = r.take(2 * out.samples.size());
    if (data != nullptr && !out.samples.empty())
        std::memcpy(out.samples.data(), data, 2 * out.samples.size());
    return !r.failed() && r.at_end();
}

bool decode(const RawMessage& raw, End& out) {
    if (raw.type != MessageType::kEnd) return false;
    ByteReader r(raw.payload.data(), raw.payload.size());
    out.t = Timestamp::from_us(r.i64());
    return !r.failed() && r.at_end();
}

bool decode(const RawMessage& raw, Stats& out) {
    if (raw.type != MessageType::kStats) return false;
    ByteReader r(raw.payload.data(), raw.payload.size());
    out.frames_received = r.u64();
    out.crc_errors = r.u64();
    out.frames_dropped = r.u64();
    out.bytes_read = r.u64();
    out.setpoints_sent = r.u64();
    out.tx_overflows = r.u64();
    out.steps = r.u64();
    out.tracker_state = r.u8();
    return !r.failed() && r.at_end();
}

void expand_depth(const DepthFrameMessage& m, std::uint16_t* depth_mm) {
    std::fill(depth_mm, depth_mm + static_cast<std::size_t>(m.width) * m.height, 0);
    std::size_t i = 0;
    for (std::size_t v = 0; v < m.height; v += m.skip) {
        for (std::size_t u = 0; u < m.width; u += m.skip)
            depth_mm[v * m.width + u] = m.samples[i++];
    }
}

void StreamDecoder::feed(const std::uint8_t* data, std::size_t length) {
    if (start_ > 0 && start_ >= buffer_.size() / 2) {  // compact now and then, not per byte
        buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(start_));
        start_ = 0;
    }
    buffer_.insert(buffer_.end(), data, data + length);
}

void StreamDecoder::skip(std::size_t n) {
    start_ += n;
    counters_.bytes_skipped += n;
}

bool StreamDecoder::next(RawMessage& out) {
    while (buffered() > 0) {
        const std::uint8_t* p = buffer_.data() + start_;
        const std::size_t have = buffered();
        if (p[0] != kMagic0 || (have >= 2 && p[1] != kMagic1)) {
            skip(1);
            continue;
        }
        if (have < kHeaderLength) return false;
        std::uint32_t length = 0;
        std::memcpy(&length, p + 4, 4);
        if (p[2] != kVersion || !known_type(p[3]) || length > kMaxPayload) {
            ++counters_.bad_headers;
            skip(1);
            continue;
        }
        const std::size_t total = kHeaderLength + length + kCrcLength;
        if (have < total) return false;
        std::uint32_t crc = 0;
        std::memcpy(&crc, p + kHeaderLength + length, 4);
        if (crc != crc32(p, kHeaderLength + length)) {
            ++counters_.crc_errors;
            skip(1);
            continue;
        }
        out.type = static_cast<MessageType>(p[3]);
        out.payload.assign(p + kHeaderLength, p + kHeaderLength + length);
        start_ += total;
        ++counters_.frames;
        return true;
    }
    return false;
}

}  // namespace kestrel::hil
