// The HIL socket protocol: every message round-trips; the decoder survives garbage, corrupted
// frames, bad headers and arbitrary read splits.
#include "platform_linux/hil/hil_protocol.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace kestrel::hil {
namespace {

std::vector<RawMessage> decode_all(const std::vector<std::uint8_t>& bytes, std::size_t split,
                                   StreamDecoder& decoder) {
    std::vector<RawMessage> out;
    for (std::size_t i = 0; i < bytes.size(); i += split) {
        decoder.feed(bytes.data() + i, std::min(split, bytes.size() - i));
        RawMessage m;
        while (decoder.next(m)) out.push_back(m);
    }
    return out;
}

hal::TargetDetection sample_detection() {
    hal::TargetDetection d;
    d.camera_id = 2;
    d.tag_id = 17;
    d.stamp = Timestamp::from_us(1234567);
    d.position = Eigen::Vector3d(0.25, -1.5, 3.75);
    d.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()));
    return d;
}

TEST(HilProtocol, Crc32MatchesTheStandardCheckValue) {
    const char* text = "123456789";
    EXPECT_EQ(crc32(reinterpret_cast<const std::uint8_t*>(text), 9), 0xCBF43926u);
}

TEST(HilProtocol, EveryMessageRoundTrips) {
    std::vector<std::uint8_t> bytes;
    Hello hello;
    hello.step_us = 5000;
    hello.depth_width = 640;
    hello.depth_height = 480;
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translate(Eigen::Vector3d(0.1, 0.2, 0.3));
    pose.rotate(Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitZ()));
    hello.camera_to_body = {Eigen::Isometry3d::Identity(), pose};
    append_hello(hello, bytes);
    append_time_step(TimeStep{Timestamp::from_us(5000), 99}, bytes);
    append_ack(Ack{Timestamp::from_us(5000), 42}, bytes);
    append_detection(sample_detection(), bytes);
    append_end(End{Timestamp::from_us(77)}, bytes);
    Stats stats;
    stats.frames_received = 5;
    stats.crc_errors = 1;
    stats.steps = 1000;
    stats.tracker_state = 4;
    append_stats(stats, bytes);

    StreamDecoder decoder;
    const std::vector<RawMessage> got = decode_all(bytes, bytes.size(), decoder);
    ASSERT_EQ(got.size(), 6u);
    Hello h;
    ASSERT_TRUE(decode(got[0], h));
    EXPECT_EQ(h.step_us, 5000u);
    EXPECT_EQ(h.depth_width, 640);
    ASSERT_EQ(h.camera_to_body.size(), 2u);
    EXPECT_TRUE(h.camera_to_body[1].isApprox(pose, 1e-12));
    TimeStep step;
    ASSERT_TRUE(decode(got[1], step));
    EXPECT_EQ(step.t.us(), 5000);
    EXPECT_EQ(step.link_bytes, 99u);
    Ack ack;
    ASSERT_TRUE(decode(got[2], ack));
    EXPECT_EQ(ack.link_bytes, 42u);
    hal::TargetDetection d;
    ASSERT_TRUE(decode(got[3], d));
    const hal::TargetDetection want = sample_detection();
    EXPECT_EQ(d.camera_id, want.camera_id);
    EXPECT_EQ(d.tag_id, want.tag_id);
    EXPECT_EQ(d.stamp.us(), want.stamp.us());
    EXPECT_EQ(d.position, want.position);
    EXPECT_EQ(d.orientation.coeffs(), want.orientation.coeffs());
    End end;
    ASSERT_TRUE(decode(got[4], end));
    EXPECT_EQ(end.t.us(), 77);
    Stats s;
    ASSERT_TRUE(decode(got[5], s));
    EXPECT_EQ(s.crc_errors, 1u);
    EXPECT_EQ(s.steps, 1000u);
    EXPECT_EQ(s.tracker_state, 4);
    // A payload decoded as the wrong type is refused.
    EXPECT_FALSE(decode(got[1], ack));
}

TEST(HilProtocol, DepthFrameIsDecimatedAndExpandedLosslesslyOnTheSkipGrid) {
    const std::uint16_t w = 7, h = 5;
    std::vector<std::uint16_t> image(w * h);
    for (std::size_t i = 0; i < image.size(); ++i) image[i] = static_cast<std::uint16_t>(1000 + i);
    DepthFrameMessage m;
    m.stamp = Timestamp::from_us(10);
    m.width = w;
    m.height = h;
    m.skip = 2;
    m.intrinsics = {300.0, 301.0, 3.0, 2.0};
    std::vector<std::uint8_t> bytes;
    append_depth_frame(m, image.data(), bytes);
    StreamDecoder decoder;
    const auto got = decode_all(bytes, 3, decoder);
    ASSERT_EQ(got.size(), 1u);
    DepthFrameMessage d;
    ASSERT_TRUE(decode(got[0], d));
    EXPECT_EQ(d.samples.size(), 4u * 3u);
    EXPECT_EQ(d.intrinsics.fy, 301.0);
    std::vector<std::uint16_t> out(w * h, 1);
    expand_depth(d, out.data());
    for (int v = 0; v < h; ++v) {
        for (int u = 0; u < w; ++u) {
            const std::uint16_t want = (u % 2 == 0 && v % 2 == 0) ? image[v * w + u] : 0;
            EXPECT_EQ(out[v * w + u], want) << u << "," << v;
        }
    }
}

TEST(HilProtocol, AnySplitOfTheStreamGivesTheSameMessages) {
    std::vector<std::uint8_t> bytes;
    for (int i = 0; i < 20; ++i)
        append_time_step(TimeStep{Timestamp::from_us(i * 5000), std::uint64_t(i)}, bytes);
    for (std::size_t split : {1u, 2u, 7u, 13u, 1000u}) {
        StreamDecoder decoder;
        const auto got = decode_all(bytes, split, decoder);
        ASSERT_EQ(got.size(), 20u) << split;
        for (int i = 0; i < 20; ++i) {
            TimeStep s;
            ASSERT_TRUE(decode(got[static_cast<std::size_t>(i)], s));
            EXPECT_EQ(s.t.us(), i * 5000);
        }
        EXPECT_EQ(decoder.counters().bytes_skipped, 0u);
    }
}

TEST(HilProtocol, GarbageAndCorruptFramesAreSkippedWithoutLosingTheNextFrame) {
    std::vector<std::uint8_t> good;
    append_ack(Ack{Timestamp::from_us(1), 1}, good);
    std::vector<std::uint8_t> bytes = {0x00, 'K', 'K', 'H', 0x07, 0xFF, 'K'};  // garbage
    bytes.insert(bytes.end(), good.begin(), good.end());
    std::vector<std::uint8_t> corrupt = good;
    corrupt[10] ^= 0x40;  // payload bit flip: CRC fails
    bytes.insert(bytes.end(), corrupt.begin(), corrupt.end());
    std::vector<std::uint8_t> bad_header = good;
    bad_header[3] = 99;  // unknown type
    bytes.insert(bytes.end(), bad_header.begin(), bad_header.end());
    // A header claiming a huge payload must not make the decoder wait forever.
    const std::uint8_t huge[] = {'K', 'H', 1, 2, 0xFF, 0xFF, 0xFF, 0x7F};
    bytes.insert(bytes.end(), huge, huge + sizeof huge);
    bytes.insert(bytes.end(), good.begin(), good.end());
    for (std::size_t split : {1u, 5u, 4096u}) {
        StreamDecoder decoder;
        const auto got = decode_all(bytes, split, decoder);
        ASSERT_EQ(got.size(), 2u) << split;
        EXPECT_EQ(decoder.counters().crc_errors, 1u);
        EXPECT_GE(decoder.counters().bad_headers, 2u);
        EXPECT_GT(decoder.counters().bytes_skipped, 0u);
        EXPECT_EQ(decoder.buffered(), 0u);
    }
}

TEST(HilProtocol, MalformedPayloadsAreRefused) {
    RawMessage raw;
    raw.type = MessageType::kTimeStep;
    raw.payload.assign(15, 0);  // one byte short
    TimeStep s;
    EXPECT_FALSE(decode(raw, s));
    raw.type = MessageType::kDepthFrame;
    std::vector<std::uint8_t> bytes;
    DepthFrameMessage m;
    m.width = 4;
    m.height = 4;
    std::vector<std::uint16_t> image(16, 5);
    append_depth_frame(m, image.data(), bytes);
    StreamDecoder decoder;
    auto got = decode_all(bytes, bytes.size(), decoder);
    ASSERT_EQ(got.size(), 1u);
    got[0].payload.pop_back();  // samples do not match width x height
    DepthFrameMessage d;
    EXPECT_FALSE(decode(got[0], d));
}

}  // namespace
}  // namespace kestrel::hil
