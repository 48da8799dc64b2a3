// The C++ half of the node-mavlink interoperability test.
//   mavlink_interop_tool write <frames.bin> <expected.json>
//       Kestrel encodes every message (and one signed frame); node checks them field by field.
//   mavlink_interop_tool read <frames.bin> <expected.json>
//       Kestrel parses what node-mavlink wrote and compares field by field with node's values.
// Field names in the JSON are node-mavlink's (camelCase); 64-bit integers travel as strings.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "link/mavlink_frame.hpp"
#include "link/mavlink_messages.hpp"
#include "link/mavlink_parser.hpp"
#include "link/mavlink_signing.hpp"
#include "platform_linux/link/sha256_mbedtls.hpp"

namespace link = kestrel::link;
using nlohmann::json;

namespace {

template <std::size_t N>
json floats(const std::array<float, N>& a) {
    json j = json::array();
    for (float v : a) j.push_back(static_cast<double>(v));
    return j;
}

json setpoint_json(const link::LocalNedSetpoint& s) {
    return {{"timeBootMs", s.time_boot_ms},
            {"x", s.x},
            {"y", s.y},
            {"z", s.z},
            {"vx", s.vx},
            {"vy", s.vy},
            {"vz", s.vz},
            {"afx", s.afx},
            {"afy", s.afy},
            {"afz", s.afz},
            {"yaw", s.yaw},
            {"yawRate", s.yaw_rate},
            {"typeMask", s.type_mask},
            {"coordinateFrame", s.coordinate_frame}};
}

// Decoded payload -> node-mavlink's field names. One place for the mapping of every message.
json fields_of(const link::Frame& f) {
    if (f.is<link::Heartbeat>()) {
        const auto m = f.as<link::Heartbeat>();
        return {{"customMode", m.custom_mode},     {"type", m.type},
                {"autopilot", m.autopilot},        {"baseMode", m.base_mode},
                {"systemStatus", m.system_status}, {"mavlinkVersion", m.mavlink_version}};
    }
    if (f.is<link::SystemTime>()) {
        const auto m = f.as<link::SystemTime>();
        return {{"timeUnixUsec", std::to_string(m.time_unix_usec)}, {"timeBootMs", m.time_boot_ms}};
    }
    if (f.is<link::AttitudeQuaternion>()) {
        const auto m = f.as<link::AttitudeQuaternion>();
        return {{"timeBootMs", m.time_boot_ms},
                {"q1", m.q1},
                {"q2", m.q2},
                {"q3", m.q3},
                {"q4", m.q4},
                {"rollspeed", m.rollspeed},
                {"pitchspeed", m.pitchspeed},
                {"yawspeed", m.yawspeed},
                {"reprOffsetQ", floats(m.repr_offset_q)}};
    }
    if (f.is<link::LocalPositionNed>()) {
        const auto m = f.as<link::LocalPositionNed>();
        return {{"timeBootMs", m.time_boot_ms},
                {"x", m.x},
                {"y", m.y},
                {"z", m.z},
                {"vx", m.vx},
                {"vy", m.vy},
                {"vz", m.vz}};
    }
    if (f.is<link::CommandLong>()) {
        const auto m = f.as<link::CommandLong>();
        json j = {{"command", m.command},
                  {"targetSystem", m.target_system},
                  {"targetComponent", m.target_component},
                  {"confirmation", m.confirmation}};
        for (int i = 0; i < 7; ++i)
            j["_param" + std::to_string(i + 1)] = m.param[static_cast<std::size_t>(i)];
        return j;
    }
    if (f.is<link::CommandAck>()) {
        const auto m = f.as<link::CommandAck>();
        return {{"command", m.command},
                {"result", m.result},
                {"progress", m.progress},
                {"resultParam2", m.result_param2},
                {"targetSystem", m.target_system},
                {"targetComponent", m.target_component}};
    }
    if (f.is<link::SetPositionTargetLocalNed>()) {
        const auto m = f.as<link::SetPositionTargetLocalNed>();
        json j = setpoint_json(m.setpoint);
        j["targetSystem"] = m.target_system;
        j["targetComponent"] = m.target_component;
        return j;
    }
    if (f.is<link::PositionTargetLocalNed>()) {
        return setpoint_json(f.as<link::PositionTargetLocalNed>().setpoint);
    }
    if (f.is<link::Timesync>()) {
        const auto m = f.as<link::Timesync>();
        return {{"tc1", std::to_string(m.tc1)},
                {"ts1", std::to_string(m.ts1)},
                {"targetSystem", m.target_system},
                {"targetComponent", m.target_component}};
    }
    if (f.is<link::Statustext>()) {
        const auto m = f.as<link::Statustext>();
        std::string text(m.text.data(), m.text.size());
        text = text.substr(0, text.find('\0'));
        return {{"severity", m.severity}, {"text", text}, {"id", m.id}, {"chunkSeq", m.chunk_seq}};
    }
    if (f.is<link::Odometry>()) {
        const auto m = f.as<link::Odometry>();
        return {{"timeUsec", std::to_string(m.time_usec)},
                {"x", m.x},
                {"y", m.y},
                {"z", m.z},
                {"q", floats(m.q)},
                {"vx", m.vx},
                {"vy", m.vy},
                {"vz", m.vz},
                {"rollspeed", m.rollspeed},
                {"pitchspeed", m.pitchspeed},
                {"yawspeed", m.yawspeed},
                {"poseCovariance", floats(m.pose_covariance)},
                {"velocityCovariance", floats(m.velocity_covariance)},
                {"frameId", m.frame_id},
                {"childFrameId", m.child_frame_id},
                {"resetCounter", m.reset_counter},
                {"estimatorType", m.estimator_type},
                {"quality", m.quality}};
    }
    return json::object();
}

link::SigningKey key_from_hex(const std::string& hex) {
    link::SigningKey key;
    for (std::size_t i = 0; i < key.bytes.size() && 2 * i + 1 < hex.size(); ++i) {
        key.bytes[i] = static_cast<std::uint8_t>(std::stoi(hex.substr(2 * i, 2), nullptr, 16));
    }
    return key;
}

const char* kKeyHex = "000102030405060708090a0b0c0d0e0f101112131415161718191a1b1c1d1e1f";

// ---- write: Kestrel -> node ----
int write_frames(const std::string& frames_path, const std::string& json_path) {
    std::vector<std::uint8_t> stream;
    json expected = {{"keyHex", kKeyHex}, {"frames", json::array()}};
    link::FrameEncoder encoder(42, 191);
    kestrel::platform::MbedtlsSha256 sha;
    link::FrameSigner signer(sha, key_from_hex(kKeyHex), 7);
    signer.set_time_unix_us(1704067200LL * 1000000LL);
    link::FrameParser<4> self_check;  // re-parse our own bytes to produce the JSON
    auto add = [&](const auto& message, bool sign) {
        encoder.set_signer(sign ? &signer : nullptr);
        std::uint8_t out[link::kMaxFrameLength];
        const auto n = encoder.encode(message, out, sizeof out);
        if (!n.ok()) return;
        stream.insert(stream.end(), out, out + n.value());
        auto sink = link::make_frame_sink([&](const link::Frame& f) {
            expected["frames"].push_back({{"name", f.info->name},
                                          {"msgid", f.msgid},
                                          {"seq", f.seq},
                                          {"sysid", f.sysid},
                                          {"compid", f.compid},
                                          {"signed", f.is_signed},
                                          {"payloadLength", f.payload_length},
                                          {"fields", fields_of(f)}});
        });
        self_check.parse(out, n.value(), sink);
    };
    link::Heartbeat hb;
    hb.type = 18;
    hb.autopilot = 8;
    hb.system_status = 4;
    add(hb, false);
    link::SystemTime st;
    st.time_unix_usec = 1704067200123456ULL;
    st.time_boot_ms = 987654;
    add(st, false);
    link::AttitudeQuaternion aq;
    aq.time_boot_ms = 1234;
    aq.q1 = 0.7071068F;
    aq.q4 = 0.7071068F;
    aq.rollspeed = 0.1F;
    aq.pitchspeed = -0.2F;
    aq.yawspeed = 0.3F;
    aq.repr_offset_q = {1.0F, 0.0F, 0.0F, 0.0F};
    add(aq, false);
    link::LocalPositionNed lp;
    lp.time_boot_ms = 55;
    lp.x = 1.25F;
    lp.y = -2.5F;
    lp.z = -10.0F;
    lp.vx = 0.125F;
    lp.vy = 3.3F;
    lp.vz = -0.01F;
    add(lp, false);
    link::CommandLong cl;
    cl.command = 176;
    cl.param = {1.0F, 6.0F, 0.0F, 0.0F, 0.0F, 0.0F, 0.0F};
    cl.target_system = 1;
    cl.target_component = 1;
    add(cl, false);
    link::CommandAck ack;  // base fields only: extensions truncated away
    ack.command = 400;
    ack.result = 4;
    add(ack, false);
    ack.progress = 80;
    ack.result_param2 = -77;
    ack.target_system = 42;
    ack.target_component = 191;
    add(ack, false);
    link::SetPositionTargetLocalNed sp;
    sp.setpoint = {5000, 1, 2, -3, 0.5F, -0.5F, 0.25F, 0.1F, 0.2F, -0.3F, 1.5F, 0.0F, 0x0800, 1};
    sp.target_system = 1;
    sp.target_component = 1;
    add(sp, false);
    link::PositionTargetLocalNed pt;
    pt.setpoint = sp.setpoint;
    pt.setpoint.yaw_rate = 0.75F;
    add(pt, false);
    link::Timesync ts;
    ts.tc1 = 0;
    ts.ts1 = 1234567890123456789LL;
    ts.target_system = 1;
    ts.target_component = 1;
    add(ts, false);
    link::Statustext text;
    text.severity = 6;
    text.set_text("Kestrel: tracking");
    add(text, false);
    link::Statustext full;
    full.severity = 4;
    full.set_text("0123456789abcdefghij0123456789abcdefghij0123456789");  // all 50 chars
    full.id = 3;
    full.chunk_seq = 1;
    add(full, false);
    link::Odometry od;
    od.time_usec = 9876543210ULL;
    od.x = 1;
    od.y = 2;
    od.z = -3;
    od.q = {0.5F, 0.5F, -0.5F, 0.5F};
    od.vx = 0.1F;
    od.vy = 0.2F;
    od.vz = 0.3F;
    od.pose_covariance[0] = NAN;  // "unknown" per the spec: compared as NaN
    od.velocity_covariance[20] = 0.5F;
    od.frame_id = 1;
    od.child_frame_id = 8;
    od.reset_counter = 2;
    od.estimator_type = 6;
    od.quality = 100;
    add(od, false);
    add(hb, true);  // signed
    std::ofstream(frames_path, std::ios::binary)
        .write(reinterpret_cast<const char*>(stream.data()),
               static_cast<std::streamsize>(stream.size()));
    std::ofstream(json_path) << expected.dump(2) << "\n";
    std::cout << "wrote " << expected["frames"].size() << " frames, " << stream.size()
              << " bytes\n";
    return expected["frames"].size() == 14 ? 0 : 1;
}

// ---- read: node -> Kestrel ----
bool same_value(const json& want, const json& got) {
    if (want.is_array()) {
        if (!got.is_array() || got.size() != want.size()) return false;
        for (std::size_t i = 0; i < want.size(); ++i) {
            if (!same_value(want[i], got[i])) return false;
        }
        return true;
    }
    if (want.is_string() || got.is_string()) return want == got;
    if (want.is_null()) return got.is_number() && std::isnan(got.get<double>());  // NaN in JSON
    if (want.is_number() && got.is_number()) {
        // Floats: node's value rounded to float32 must be exactly what Kestrel decoded.
        const double w = want.get<double>();
        const double g = got.get<double>();
        if (std::isnan(g)) return false;
        return static_cast<float>(w) == static_cast<float>(g) && (want.is_number_float() || w == g);
    }
    return want == got;
}

int read_frames(const std::string& frames_path, const std::string& json_path) {
    std::ifstream in(frames_path, std::ios::binary);
    const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                          std::istreambuf_iterator<char>());
    json expected;
    std::ifstream(json_path) >> expected;
    kestrel::platform::MbedtlsSha256 sha;
    link::SignatureVerifierConfig config;
    config.require_signing = false;
    link::SignatureVerifier<8> verifier(sha, key_from_hex(expected["keyHex"].get<std::string>()),
                                        config);
    link::FrameParser<8> parser;
    parser.set_verifier(&verifier);
    std::vector<json> got;
    auto sink = link::make_frame_sink([&](const link::Frame& f) {
        got.push_back({{"name", f.info->name},
                       {"msgid", f.msgid},
                       {"seq", f.seq},
                       {"sysid", f.sysid},
                       {"compid", f.compid},
                       {"signed", f.is_signed},
                       {"signatureValid", f.signature == link::SignatureCheck::kValid},
                       {"payloadLength", f.payload_length},
                       {"fields", fields_of(f)}});
    });
    parser.parse(bytes.data(), bytes.size(), sink);
    int failures = 0;
    const json& frames = expected["frames"];
    if (got.size() != frames.size()) {
        std::cerr << "frame count: node wrote " << frames.size() << ", Kestrel parsed "
                  << got.size() << "\n";
        ++failures;
    }
    for (std::size_t i = 0; i < std::min(got.size(), frames.size()); ++i) {
        const json& want = frames[i];
        const json& have = got[i];
        for (const char* key : {"msgid", "seq", "sysid", "compid", "signed", "payloadLength"}) {
            if (want.contains(key) && want[key] != have[key]) {
                std::cerr << "frame " << i << " " << want["name"] << ": " << key << " " << want[key]
                          << " != " << have[key] << "\n";
                ++failures;
            }
        }
        if (want.value("signed", false) && !have["signatureValid"].get<bool>()) {
            std::cerr << "frame " << i << ": signature not valid\n";
            ++failures;
        }
        for (const auto& [name, value] : want["fields"].items()) {
            if (!have["fields"].contains(name) || !same_value(value, have["fields"][name])) {
                std::cerr << "frame " << i << " " << want["name"] << "." << name << ": node "
                          << value << " kestrel " << have["fields"].value(name, json()) << "\n";
                ++failures;
            }
        }
    }
    const link::ParserCounters& c = parser.counters();
    std::cout << "parsed " << got.size() << "/" << frames.size() << " frames; crc_errors "
              << c.crc_errors << ", unknown_ids " << c.unknown_message_ids << ", bytes_skipped "
              << c.bytes_skipped << ", sequence_lost " << c.sequence_lost << "; " << failures
              << " mismatches\n";
    if (expected.contains("expectSequenceLost") &&
        c.sequence_lost != expected["expectSequenceLost"].get<std::uint64_t>()) {
        std::cerr << "sequence_lost " << c.sequence_lost << " expected "
                  << expected["expectSequenceLost"] << "\n";
        ++failures;
    }
    return failures == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 4) {
        std::cerr << "usage: mavlink_interop_tool write|read <frames.bin> <expected.json>\n";
        return 2;
    }
    const std::string mode = argv[1];
    try {
        if (mode == "write") return write_frames(argv[2], argv[3]);
        if (mode == "read") return read_frames(argv[2], argv[3]);
    } catch (const std::exception& e) {
        std::cerr << "mavlink_interop_tool: " << e.what() << "\n";
        return 1;
    }
    std::cerr << "unknown mode " << mode << "\n";
    return 2;
}
