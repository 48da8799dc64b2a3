// The MAVLink 2 messages Kestrel speaks. kMessageTable is the single source of truth for ids,
// names, payload lengths and CRC_EXTRA; every struct below looks its numbers up there, and its
// encode/decode write the fields in wire order (largest type first, extensions last in XML order).
// Structs hold wire values and wire frames (NED/FRD); link/frames.hpp converts to ENU/FLU.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace kestrel::link {

constexpr std::size_t kMaxPayloadLength = 255;

struct MessageInfo {
    std::uint32_t id;
    const char* name;
    std::uint8_t base_length;  // payload bytes without extension fields (what CRC_EXTRA covers)
    std::uint8_t max_length;   // payload bytes with every extension field
    std::uint8_t crc_extra;
};

// Values from common.xml / minimal.xml (checked against mavlink-mappings by tests/interop and
// recomputed from the field lists by tests/link/mavlink_messages_test.cpp).
inline constexpr std::array<MessageInfo, 11> kMessageTable{{
    {0, "HEARTBEAT", 9, 9, 50},
    {2, "SYSTEM_TIME", 12, 12, 137},
    {31, "ATTITUDE_QUATERNION", 32, 48, 246},
    {32, "LOCAL_POSITION_NED", 28, 28, 185},
    {76, "COMMAND_LONG", 33, 33, 152},
    {77, "COMMAND_ACK", 3, 10, 143},
    {84, "SET_POSITION_TARGET_LOCAL_NED", 53, 53, 143},
    {85, "POSITION_TARGET_LOCAL_NED", 51, 51, 140},
    {111, "TIMESYNC", 16, 18, 34},
    {253, "STATUSTEXT", 51, 54, 83},
    {331, "ODOMETRY", 230, 233, 91},
}};

// nullptr when Kestrel does not know the message.
constexpr const MessageInfo* find_message(std::uint32_t id) {
    for (const MessageInfo& info : kMessageTable) {
        if (info.id == id) return &info;
    }
    return nullptr;
}

// Every message struct: kId, encode() writing message_info(kId).max_length bytes, decode() reading
// a payload that the parser has zero-filled to the full length.
#define KESTREL_LINK_MESSAGE(Name, id_value)                                  \
    static constexpr std::uint32_t kId = id_value;                            \
    static constexpr const MessageInfo& info() { return *find_message(kId); } \
    void encode(std::uint8_t* payload) const;                                 \
    static Name decode(const std::uint8_t* payload)

struct Heartbeat {
    std::uint32_t custom_mode = 0;
    std::uint8_t type = 0;
    std::uint8_t autopilot = 0;
    std::uint8_t base_mode = 0;
    std::uint8_t system_status = 0;
    std::uint8_t mavlink_version = 3;
    KESTREL_LINK_MESSAGE(Heartbeat, 0);
};

struct SystemTime {
    std::uint64_t time_unix_usec = 0;
    std::uint32_t time_boot_ms = 0;
    KESTREL_LINK_MESSAGE(SystemTime, 2);
};

struct AttitudeQuaternion {
    std::uint32_t time_boot_ms = 0;
    float q1 = 1.0F, q2 = 0.0F, q3 = 0.0F, q4 = 0.0F;  // w, x, y, z: body FRD -> local NED
    float rollspeed = 0.0F, pitchspeed = 0.0F, yawspeed = 0.0F;
    std::array<float, 4> repr_offset_q{};  // extension
    KESTREL_LINK_MESSAGE(AttitudeQuaternion, 31);
};

struct LocalPositionNed {
    std::uint32_t time_boot_ms = 0;
    float x = 0.0F, y = 0.0F, z = 0.0F, vx = 0.0F, vy = 0.0F, vz = 0.0F;
    KESTREL_LINK_MESSAGE(LocalPositionNed, 32);
};

struct CommandLong {
    std::array<float, 7> param{};  // param1..param7
    std::uint16_t command = 0;
    std::uint8_t target_system = 0;
    std::uint8_t target_component = 0;
    std::uint8_t confirmation = 0;
    KESTREL_LINK_MESSAGE(CommandLong, 76);
};

struct CommandAck {
    std::uint16_t command = 0;
    std::uint8_t result = 0;
    std::uint8_t progress = 0;          // extension
    std::int32_t result_param2 = 0;     // extension
    std::uint8_t target_system = 0;     // extension
    std::uint8_t target_component = 0;  // extension
    KESTREL_LINK_MESSAGE(CommandAck, 77);
};

// The setpoint fields shared by messages 84 and 85.
struct LocalNedSetpoint {
    std::uint32_t time_boot_ms = 0;
    float x = 0.0F, y = 0.0F, z = 0.0F, vx = 0.0F, vy = 0.0F, vz = 0.0F;
    float afx = 0.0F, afy = 0.0F, afz = 0.0F, yaw = 0.0F, yaw_rate = 0.0F;
    std::uint16_t type_mask = 0;
    std::uint8_t coordinate_frame = 1;  // MAV_FRAME_LOCAL_NED
};

struct SetPositionTargetLocalNed {
    LocalNedSetpoint setpoint;
    std::uint8_t target_system = 0;
    std::uint8_t target_component = 0;
    KESTREL_LINK_MESSAGE(SetPositionTargetLocalNed, 84);
};

struct PositionTargetLocalNed {
    LocalNedSetpoint setpoint;
    KESTREL_LINK_MESSAGE(PositionTargetLocalNed, 85);
};

struct Timesync {
    std::int64_t tc1 = 0;               // ns
    std::int64_t ts1 = 0;               // ns
    std::uint8_t target_system = 0;     // extension
    std::uint8_t target_component = 0;  // extension
    KESTREL_LINK_MESSAGE(Timesync, 111);
};

struct Statustext {
    static constexpr std::size_t kTextLength = 50;
    std::uint8_t severity = 0;
    std::array<char, kTextLength> text{};  // not NUL-terminated when all 50 are used
    std::uint16_t id = 0;                  // extension
    std::uint8_t chunk_seq = 0;            // extension
    // Copies up to 50 characters of a NUL-terminated string, zero-padding the rest.
    void set_text(const char* message);
    KESTREL_LINK_MESSAGE(Statustext, 253);
};

struct Odometry {
    static constexpr std::size_t kCovarianceLength = 21;
    std::uint64_t time_usec = 0;
    float x = 0.0F, y = 0.0F, z = 0.0F;
    std::array<float, 4> q{1.0F, 0.0F, 0.0F, 0.0F};  // w, x, y, z
    float vx = 0.0F, vy = 0.0F, vz = 0.0F;
    float rollspeed = 0.0F, pitchspeed = 0.0F, yawspeed = 0.0F;
    std::array<float, kCovarianceLength> pose_covariance{};
    std::array<float, kCovarianceLength> velocity_covariance{};
    std::uint8_t frame_id = 0;
    std::uint8_t child_frame_id = 0;
    std::uint8_t reset_counter = 0;   // extension
    std::uint8_t estimator_type = 0;  // extension
    std::int8_t quality = 0;          // extension
    KESTREL_LINK_MESSAGE(Odometry, 331);
};

#undef KESTREL_LINK_MESSAGE

}  // namespace kestrel::link
