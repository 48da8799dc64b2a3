// CRC, the message table (recomputed from the XML field lists), the golden frame, truncation and
// a round trip of every message.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <string>
#include <vector>

#include "link/mavlink_crc.hpp"
#include "link/mavlink_frame.hpp"
#include "link/mavlink_messages.hpp"
#include "link/mavlink_parser.hpp"
#include "link_test_support.hpp"

namespace kestrel::link {
namespace {

TEST(MavlinkCrc, CheckValue) {
    const char* text = "123456789";
    EXPECT_EQ(crc_calculate(reinterpret_cast<const std::uint8_t*>(text), 9), 0x6F91);
    std::uint16_t crc = kCrcInit;
    for (int i = 0; i < 9; ++i) crc = crc_accumulate(static_cast<std::uint8_t>(text[i]), crc);
    EXPECT_EQ(crc, 0x6F91);
}

// A field as written in common.xml: the documented CRC_EXTRA is computed from these.
struct XmlField {
    const char* type;  // element type
    const char* name;
    int size;          // element size in bytes
    int array_length;  // 0 for scalars
    bool extension;
};

struct XmlMessage {
    std::uint32_t id;
    const char* name;
    std::vector<XmlField> fields;  // XML order
};

std::vector<XmlMessage> xml_messages() {
    const auto u8 = [](const char* n) { return XmlField{"uint8_t", n, 1, 0, false}; };
    const auto u16 = [](const char* n) { return XmlField{"uint16_t", n, 2, 0, false}; };
    const auto u32 = [](const char* n) { return XmlField{"uint32_t", n, 4, 0, false}; };
    const auto f = [](const char* n) { return XmlField{"float", n, 4, 0, false}; };
    const auto ext = [](XmlField x) {
        x.extension = true;
        return x;
    };
    std::vector<XmlField> setpoint_floats;
    for (const char* n :
         {"x", "y", "z", "vx", "vy", "vz", "afx", "afy", "afz", "yaw", "yaw_rate"}) {
        setpoint_floats.push_back(f(n));
    }
    std::vector<XmlField> set_target = {u32("time_boot_ms"), u8("target_system"),
                                        u8("target_component"), u8("coordinate_frame"),
                                        u16("type_mask")};
    set_target.insert(set_target.end(), setpoint_floats.begin(), setpoint_floats.end());
    std::vector<XmlField> target = {u32("time_boot_ms"), u8("coordinate_frame"), u16("type_mask")};
    target.insert(target.end(), setpoint_floats.begin(), setpoint_floats.end());
    return {
        {0,
         "HEARTBEAT",
         {u8("type"), u8("autopilot"), u8("base_mode"), u32("custom_mode"), u8("system_status"),
          u8("mavlink_version")}},
        {2, "SYSTEM_TIME", {{"uint64_t", "time_unix_usec", 8, 0, false}, u32("time_boot_ms")}},
        {31,
         "ATTITUDE_QUATERNION",
         {u32("time_boot_ms"),
          f("q1"),
          f("q2"),
          f("q3"),
          f("q4"),
          f("rollspeed"),
          f("pitchspeed"),
          f("yawspeed"),
          {"float", "repr_offset_q", 4, 4, true}}},
        {32,
         "LOCAL_POSITION_NED",
         {u32("time_boot_ms"), f("x"), f("y"), f("z"), f("vx"), f("vy"), f("vz")}},
        {76,
         "COMMAND_LONG",
         {u8("target_system"), u8("target_component"), u16("command"), u8("confirmation"),
          f("param1"), f("param2"), f("param3"), f("param4"), f("param5"), f("param6"),
          f("param7")}},
        {77,
         "COMMAND_ACK",
         {u16("command"),
          u8("result"),
          ext(u8("progress")),
          {"int32_t", "result_param2", 4, 0, true},
          ext(u8("target_system")),
          ext(u8("target_component"))}},
        {84, "SET_POSITION_TARGET_LOCAL_NED", set_target},
        {85, "POSITION_TARGET_LOCAL_NED", target},
        {111,
         "TIMESYNC",
         {{"int64_t", "tc1", 8, 0, false},
          {"int64_t", "ts1", 8, 0, false},
          ext(u8("target_system")),
          ext(u8("target_component"))}},
        {253,
         "STATUSTEXT",
         {u8("severity"), {"char", "text", 1, 50, false}, ext(u16("id")), ext(u8("chunk_seq"))}},
        {331,
         "ODOMETRY",
         {{"uint64_t", "time_usec", 8, 0, false},
          u8("frame_id"),
          u8("child_frame_id"),
          f("x"),
          f("y"),
          f("z"),
          {"float", "q", 4, 4, false},
          f("vx"),
          f("vy"),
          f("vz"),
          f("rollspeed"),
          f("pitchspeed"),
          f("yawspeed"),
          {"float", "pose_covariance", 4, 21, false},
          {"float", "velocity_covariance", 4, 21, false},
          ext(u8("reset_counter")),
          ext(u8("estimator_type")),
          {"int8_t", "quality", 1, 0, true}}},
    };
}

std::uint16_t crc_string(const std::string& s, std::uint16_t crc) {
    return crc_accumulate(reinterpret_cast<const std::uint8_t*>(s.data()), s.size(), crc);
}

// The documented rule: CRC over "NAME " then, for each base field in wire order (stable sort by
// element size, largest first), "type " "name " and the array length byte; extensions excluded.
TEST(MavlinkMessages, TableMatchesCrcExtraAndLengthsComputedFromXml) {
    const std::vector<XmlMessage> messages = xml_messages();
    ASSERT_EQ(messages.size(), kMessageTable.size());
    for (const XmlMessage& m : messages) {
        const MessageInfo* info = find_message(m.id);
        ASSERT_NE(info, nullptr) << m.name;
        EXPECT_STREQ(info->name, m.name);
        std::vector<XmlField> base;
        int base_length = 0;
        int max_length = 0;
        for (const XmlField& x : m.fields) {
            const int bytes = x.size * std::max(1, x.array_length);
            max_length += bytes;
            if (!x.extension) {
                base.push_back(x);
                base_length += bytes;
            }
        }
        std::stable_sort(base.begin(), base.end(),
                         [](const XmlField& a, const XmlField& b) { return a.size > b.size; });
        std::uint16_t crc = crc_string(std::string(m.name) + " ", kCrcInit);
        for (const XmlField& x : base) {
            crc = crc_string(std::string(x.type) + " ", crc);
            crc = crc_string(std::string(x.name) + " ", crc);
            if (x.array_length > 0)
                crc = crc_accumulate(static_cast<std::uint8_t>(x.array_length), crc);
        }
        const auto crc_extra = static_cast<std::uint8_t>((crc & 0xFF) ^ (crc >> 8));
        EXPECT_EQ(info->crc_extra, crc_extra) << m.name;
        EXPECT_EQ(info->base_length, base_length) << m.name;
        EXPECT_EQ(info->max_length, max_length) << m.name;
    }
    EXPECT_EQ(find_message(12345), nullptr);
}

TEST(MavlinkFrame, GoldenHeartbeat) {
    Heartbeat hb;
    hb.type = 18;
    hb.autopilot = 8;
    hb.system_status = 4;
    hb.mavlink_version = 3;
    const std::vector<std::uint8_t> bytes = test::frame_bytes(hb, 0, 1, 191);
    const std::vector<std::uint8_t> golden = {0xFD, 0x09, 0x00, 0x00, 0x00, 0x01, 0xBF,
                                              0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
                                              0x12, 0x08, 0x00, 0x04, 0x03, 0xAE, 0xC6};
    EXPECT_EQ(bytes, golden);
}

TEST(MavlinkFrame, TruncatesTrailingZerosButKeepsOneByte) {
    CommandAck ack;  // all zero: one byte stays
    std::vector<std::uint8_t> bytes = test::frame_bytes(ack);
    EXPECT_EQ(bytes[1], 1);
    EXPECT_EQ(bytes.size(), kHeaderLengthV2 + 1 + kChecksumLength);
    ack.command = 400;
    ack.result = 4;  // base fields only: extensions are zero and stripped
    bytes = test::frame_bytes(ack);
    EXPECT_EQ(bytes[1], 3);
    ack.target_component = 1;  // last extension byte set: nothing stripped
    bytes = test::frame_bytes(ack);
    EXPECT_EQ(bytes[1], 10);
}

TEST(MavlinkFrame, EncoderRejectsUnknownIdAndSmallBuffer) {
    FrameEncoder encoder(1, 1);
    std::uint8_t payload[4] = {1, 2, 3, 4};
    std::uint8_t out[kMaxFrameLength];
    EXPECT_EQ(encoder.encode_payload(9999, payload, 4, out, sizeof out).status(),
              Status::kUnknownName);
    EXPECT_EQ(encoder.encode(test::sample_heartbeat(), out, 10).status(),
              Status::kCapacityExceeded);
    EXPECT_EQ(encoder.next_sequence(), 0);  // nothing sent
    EXPECT_TRUE(encoder.encode(test::sample_heartbeat(), out, sizeof out).ok());
    EXPECT_EQ(encoder.next_sequence(), 1);
}

// Encode -> frame -> parse -> decode -> encode again must give the same payload, every byte.
template <typename Message>
void expect_round_trip(const Message& message) {
    SCOPED_TRACE(Message::info().name);
    std::uint8_t original[kMaxPayloadLength];
    std::memset(original, 0xA5, sizeof original);
    message.encode(original);
    // encode() writes exactly max_length bytes.
    EXPECT_EQ(original[Message::info().max_length], 0xA5);
    test::Collector sink;
    FrameParser<4> parser;
    const std::vector<std::uint8_t> bytes = test::frame_bytes(message, 42, 7, 9);
    parser.parse(bytes.data(), bytes.size(), sink);
    ASSERT_EQ(sink.frames.size(), 1U);
    const Frame& frame = sink.frames[0].frame;
    EXPECT_EQ(frame.msgid, Message::kId);
    EXPECT_EQ(frame.seq, 42);
    EXPECT_EQ(frame.sysid, 7);
    EXPECT_EQ(frame.compid, 9);
    ASSERT_TRUE(frame.is<Message>());
    const Message decoded = frame.as<Message>();
    std::uint8_t again[kMaxPayloadLength];
    decoded.encode(again);
    EXPECT_EQ(0, std::memcmp(original, again, Message::info().max_length));
}

TEST(MavlinkMessages, RoundTripEveryMessage) {
    expect_round_trip(test::sample_heartbeat());
    SystemTime st;
    st.time_unix_usec = 1700000000123456ULL;
    st.time_boot_ms = 123456;
    expect_round_trip(st);
    AttitudeQuaternion aq;
    aq.time_boot_ms = 99;
    aq.q1 = 0.5F;
    aq.q2 = 0.5F;
    aq.q3 = -0.5F;
    aq.q4 = 0.5F;
    aq.rollspeed = 1.0F;
    aq.pitchspeed = -2.0F;
    aq.yawspeed = 3.0F;
    aq.repr_offset_q = {1.0F, 0.0F, 0.0F, 0.25F};
    expect_round_trip(aq);
    LocalPositionNed lp;
    lp.time_boot_ms = 5;
    lp.x = 1;
    lp.y = 2;
    lp.z = -3;
    lp.vx = 0.5F;
    lp.vy = -0.5F;
    lp.vz = 0.25F;
    expect_round_trip(lp);
    CommandLong cl;
    cl.param = {1, 6, 0, 0, 0, 0, 7.5F};
    cl.command = 176;
    cl.target_system = 1;
    cl.target_component = 1;
    cl.confirmation = 2;
    expect_round_trip(cl);
    CommandAck ack;
    ack.command = 176;
    ack.result = 0;
    ack.progress = 50;
    ack.result_param2 = -12345;
    ack.target_system = 255;
    ack.target_component = 190;
    expect_round_trip(ack);
    SetPositionTargetLocalNed sp;
    sp.setpoint = {1000, 1, 2, -3, 0.1F, 0.2F, 0.3F, 0.01F, 0.02F, 0.03F, 1.57F, 0.0F, 0x0800, 1};
    sp.target_system = 1;
    sp.target_component = 1;
    expect_round_trip(sp);
    PositionTargetLocalNed pt;
    pt.setpoint = sp.setpoint;
    pt.setpoint.coordinate_frame = 1;
    expect_round_trip(pt);
    Timesync ts;
    ts.tc1 = -1;
    ts.ts1 = 1234567890123456789LL;
    ts.target_system = 1;
    ts.target_component = 1;
    expect_round_trip(ts);
    Statustext text;
    text.severity = 6;
    text.set_text("Kestrel: offboard engaged");
    text.id = 513;
    text.chunk_seq = 2;
    expect_round_trip(text);
    Statustext full;
    full.set_text("01234567890123456789012345678901234567890123456789XYZ");  // cut at 50
    EXPECT_EQ(full.text[49], '9');
    expect_round_trip(full);
    expect_round_trip(test::sample_odometry());
}

TEST(MavlinkMessages, OdometryFieldsSurviveAndExtensionsDecodeAsZeroWhenTruncated) {
    const Odometry m = test::sample_odometry();
    std::vector<std::uint8_t> bytes = test::frame_bytes(m);
    test::Collector sink;
    FrameParser<4> parser;
    parser.parse(bytes.data(), bytes.size(), sink);
    ASSERT_EQ(sink.frames.size(), 1U);
    const Odometry d = sink.frames[0].frame.as<Odometry>();
    EXPECT_EQ(d.time_usec, m.time_usec);
    EXPECT_EQ(d.q, m.q);
    EXPECT_EQ(d.velocity_covariance, m.velocity_covariance);
    EXPECT_EQ(d.child_frame_id, 12);
    EXPECT_EQ(d.reset_counter, 7);
    EXPECT_EQ(d.quality, -1);

    // A sender with the base definition only (230 bytes): the extensions read as zero.
    std::uint8_t payload[kMaxPayloadLength];
    m.encode(payload);
    FrameEncoder encoder(1, 1);
    std::uint8_t out[kMaxFrameLength];
    const Result<std::size_t> n =
        encoder.encode_payload(Odometry::kId, payload, 230, out, sizeof out);
    ASSERT_TRUE(n.ok());
    sink.frames.clear();
    parser.parse(out, n.value(), sink);
    ASSERT_EQ(sink.frames.size(), 1U);
    const Odometry base = sink.frames[0].frame.as<Odometry>();
    EXPECT_EQ(base.child_frame_id, 12);
    EXPECT_EQ(base.reset_counter, 0);
    EXPECT_EQ(base.quality, 0);
}

}  // namespace
}  // namespace kestrel::link
