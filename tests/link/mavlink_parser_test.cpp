// The parser on hostile byte streams: splits at every point, garbage, truncation, wrong lengths,
// wrong CRCs, unknown ids, foreign incompat flags, MAVLink 1, random bytes and a flood.
#include "link/mavlink_parser.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <initializer_list>
#include <vector>

#include "alloc_guard.hpp"
#include "base/rng.hpp"
#include "link/mavlink_crc.hpp"
#include "link/mavlink_frame.hpp"
#include "link_test_support.hpp"

namespace kestrel::link {
namespace {

using Bytes = std::vector<std::uint8_t>;

void append(Bytes& to, const Bytes& from) { to.insert(to.end(), from.begin(), from.end()); }

Bytes two_frames() {
    Bytes s = test::frame_bytes(test::sample_heartbeat(), 0);
    append(s, test::frame_bytes(test::sample_odometry(), 1));
    return s;
}

TEST(MavlinkParser, StreamSplitAtEveryPointGivesTheSameFrames) {
    const Bytes stream = two_frames();
    for (std::size_t cut = 0; cut <= stream.size(); ++cut) {
        FrameParser<4> parser;
        test::Collector sink;
        parser.parse(stream.data(), cut, sink);
        parser.parse(stream.data() + cut, stream.size() - cut, sink);
        ASSERT_EQ(sink.frames.size(), 2U) << "cut " << cut;
        EXPECT_EQ(sink.frames[0].frame.msgid, Heartbeat::kId);
        EXPECT_EQ(sink.frames[1].frame.msgid, Odometry::kId);
        EXPECT_EQ(parser.counters().crc_errors, 0U);
        EXPECT_EQ(parser.counters().sequence_lost, 0U);
    }
}

TEST(MavlinkParser, GarbagePrefixSuffixAndFalseStarts) {
    Bytes stream = {0x00, 0xFD, 0x01, 0xFD, 0xFD, 0x55, 0xFE, 0x02, 0x10};
    append(stream, test::frame_bytes(test::sample_heartbeat(), 0));
    append(stream, {0xFD, 0x09, 0x00});  // a false start right between two frames
    append(stream, test::frame_bytes(test::sample_heartbeat(), 1));
    append(stream, {0x33, 0xFD, 0x20});  // suffix: an unfinished false start
    FrameParser<4> parser;
    test::Collector sink;
    parser.parse(stream.data(), stream.size(), sink);
    EXPECT_EQ(sink.frames.size(), 2U);
    EXPECT_EQ(parser.counters().frames_ok, 2U);
    EXPECT_EQ(sink.frames[1].bytes, test::frame_bytes(test::sample_heartbeat(), 1));
    EXPECT_LE(parser.bytes_held(), 3U);
}

TEST(MavlinkParser, FalseStartSwallowingAValidFrameIsRescanned) {
    // 0xFD + a header claiming a long known message, then a complete valid frame inside it.
    Bytes stream = {0xFD, 200, 0x00, 0x00, 0x00, 0x01, 0x01, 0x4B, 0x01, 0x00};  // ODOMETRY id
    append(stream, test::frame_bytes(test::sample_heartbeat(), 0));
    stream.resize(stream.size() + 250, 0x11);  // filler until the false frame "ends"
    append(stream, test::frame_bytes(test::sample_heartbeat(), 1));
    FrameParser<4> parser;
    test::Collector sink;
    parser.parse(stream.data(), stream.size(), sink);
    ASSERT_EQ(sink.frames.size(), 2U);
    EXPECT_EQ(sink.frames[0].frame.seq, 0);
    EXPECT_EQ(parser.counters().crc_errors, 1U);
}

TEST(MavlinkParser, WrongCrcWrongLengthTruncatedAndUnknown) {
    const Bytes good = test::frame_bytes(test::sample_heartbeat(), 0);
    ASSERT_GT(good.size(), 12U);
    Bytes bad_crc = good;
    // Indexing from a known size (GCC 12 at -O3 cannot prove back() in range and warns).
    bad_crc[good.size() - 1] ^= 0x01;
    Bytes bad_length = good;
    bad_length[1] = 8;  // header says 8, 9 follow: CRC cannot match
    Bytes truncated(good.begin(), good.begin() + 12);
    Bytes unknown = good;
    unknown[7] = 0x39;  // msgid 0x000039 = 57: not in the table
    Bytes foreign_flags = good;
    foreign_flags[2] = 0x02;
    Bytes stream;
    for (const Bytes* b :
         std::initializer_list<const Bytes*>{&bad_crc, &good, &bad_length, &good, &unknown, &good,
                                             &foreign_flags, &truncated, &good}) {
        append(stream, *b);
    }
    FrameParser<4> parser;
    test::Collector sink;
    parser.parse(stream.data(), stream.size(), sink);
    EXPECT_EQ(sink.frames.size(), 4U);
    const ParserCounters& c = parser.counters();
    EXPECT_EQ(c.frames_ok, 4U);
    EXPECT_EQ(c.crc_errors, 3U);  // bad_crc, bad_length, the truncated frame running into `good`
    EXPECT_EQ(c.unknown_message_ids, 1U);
    EXPECT_EQ(c.bad_incompat_flags, 1U);
}

TEST(MavlinkParser, AcceptsUntrimmedAndLongerPayloads) {
    Heartbeat hb;  // custom_mode 0 etc: normally truncated
    std::uint8_t payload[kMaxPayloadLength] = {};
    hb.encode(payload);
    // Hand-built untrimmed frame of 9 bytes, and one of 12 (a newer definition with extensions).
    for (std::size_t length : {std::size_t{9}, std::size_t{12}, std::size_t{0}}) {
        std::uint8_t frame[kMaxFrameLength] = {
            kMagicV2, static_cast<std::uint8_t>(length), 0, 0, 5, 1, 1, 0, 0, 0};
        std::memcpy(frame + kHeaderLengthV2, payload, length);
        const std::uint16_t crc =
            frame_checksum(frame, kHeaderLengthV2, length, Heartbeat::info().crc_extra);
        frame[kHeaderLengthV2 + length] = static_cast<std::uint8_t>(crc);
        frame[kHeaderLengthV2 + length + 1] = static_cast<std::uint8_t>(crc >> 8);
        FrameParser<4> parser;
        test::Collector sink;
        parser.parse(frame, kHeaderLengthV2 + length + 2, sink);
        ASSERT_EQ(sink.frames.size(), 1U) << length;
        EXPECT_EQ(sink.frames[0].frame.as<Heartbeat>().mavlink_version, length == 0 ? 0 : 3);
    }
}

TEST(MavlinkParser, SequenceGapsPerSender) {
    Bytes stream;
    for (std::uint8_t seq : {0, 1, 2, 5, 6})
        append(stream, test::frame_bytes(test::sample_heartbeat(), seq, 1, 1));
    for (std::uint8_t seq : {250, 251, 0})
        append(stream, test::frame_bytes(test::sample_heartbeat(), seq, 2, 1));
    append(stream, test::frame_bytes(test::sample_heartbeat(), 0, 2, 1));  // repeat
    FrameParser<4> parser;
    test::CountingSink sink;
    parser.parse(stream.data(), stream.size(), sink);
    EXPECT_EQ(sink.count, 9U);
    EXPECT_EQ(parser.counters().sequence_lost, 2U + 4U);  // 3,4 and 252..255
    EXPECT_EQ(parser.counters().sequence_repeats, 1U);
    // A table of one sender: the second sender is counted as untracked.
    FrameParser<1> small;
    small.parse(stream.data(), stream.size(), sink);
    EXPECT_EQ(small.counters().untracked_senders, 4U);
}

TEST(MavlinkParser, Mavlink1FramesAreCountedAndSkipped) {
    // A v1 HEARTBEAT: FE len seq sys comp msgid payload crc.
    Heartbeat hb = test::sample_heartbeat();
    std::uint8_t frame[32] = {kMagicV1, 9, 3, 1, 1, 0};
    hb.encode(frame + kHeaderLengthV1);
    const std::uint16_t crc =
        frame_checksum(frame, kHeaderLengthV1, 9, Heartbeat::info().crc_extra);
    frame[15] = static_cast<std::uint8_t>(crc);
    frame[16] = static_cast<std::uint8_t>(crc >> 8);
    Bytes stream(frame, frame + 17);
    append(stream, test::frame_bytes(hb, 0));
    FrameParser<4> parser;
    test::CountingSink sink;
    parser.parse(stream.data(), stream.size(), sink);
    EXPECT_EQ(sink.count, 1U);
    EXPECT_EQ(parser.counters().mavlink1_frames, 1U);
    EXPECT_EQ(parser.counters().crc_errors, 0U);
}

// Seeded random garbage between thousands of valid frames: every valid frame gets through
// unless garbage was spliced into it, no crash, bounded buffer.
TEST(MavlinkParser, RandomGarbageAroundThousandsOfFrames) {
    Rng rng(20240909);
    Bytes stream;
    std::size_t valid = 0;
    std::uint8_t seq = 0;
    for (int i = 0; i < 3000; ++i) {
        const std::size_t garbage = rng.below(40);
        for (std::size_t g = 0; g < garbage; ++g) {
            // Plenty of start bytes, to provoke false starts.
            stream.push_back(rng.below(4) == 0 ? kMagicV2
                                               : static_cast<std::uint8_t>(rng.below(256)));
        }
        const Bytes frame = (i % 3 == 0) ? test::frame_bytes(test::sample_odometry(), seq)
                                         : test::frame_bytes(test::sample_heartbeat(), seq);
        append(stream, frame);
        ++seq;
        ++valid;
    }
    FrameParser<4> parser;
    test::CountingSink sink;
    parser.parse(stream.data(), stream.size(), sink);
    const ParserCounters& c = parser.counters();
    // A random header could only hide a frame if its own CRC matched: with 16-bit CRCs that is
    // possible but rare, and the frame behind it is then rescanned anyway.
    EXPECT_EQ(sink.count, valid);
    EXPECT_EQ(c.frames_ok, valid);
    EXPECT_EQ(c.sequence_lost, 0U);
    EXPECT_GT(c.unknown_message_ids + c.bad_incompat_flags + c.crc_errors, 100U);
    EXPECT_LT(parser.bytes_held(), kMaxFrameLength);
}

TEST(MavlinkParser, PureRandomBytesNeverCrash) {
    Rng rng(7);
    FrameParser<4> parser;
    test::CountingSink sink;
    for (int i = 0; i < 200000; ++i) {
        parser.parse_byte(static_cast<std::uint8_t>(rng.below(256)), sink);
        ASSERT_LE(parser.bytes_held(), kMaxFrameLength);
    }
    EXPECT_EQ(parser.counters().frames_ok, sink.count);
}

TEST(MavlinkParser, FloodWithoutHeap) {
    const Bytes one = test::frame_bytes(test::sample_odometry(), 0);
    FrameParser<4> parser;
    test::CountingSink sink;
    FrameEncoder encoder(1, 1);
    std::uint8_t out[kMaxFrameLength];
    const Odometry odom = test::sample_odometry();
    kestrel::test::NoHeapScope guard("parser+encoder flood");
    for (int i = 0; i < 20000; ++i) {
        const Result<std::size_t> n = encoder.encode(odom, out, sizeof out);
        ASSERT_TRUE(n.ok());
        parser.parse(out, n.value(), sink);
    }
    EXPECT_EQ(sink.count, 20000U);
    EXPECT_EQ(parser.counters().sequence_lost, 0U);
    EXPECT_EQ(sink.last_seq, static_cast<std::uint8_t>(19999 % 256));
}

}  // namespace
}  // namespace kestrel::link
