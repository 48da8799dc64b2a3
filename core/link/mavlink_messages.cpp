#include "link/mavlink_messages.hpp"

#include "link/mavlink_wire.hpp"

namespace kestrel::link {
namespace {

// Sequential field writer/reader: the order of the calls below IS the wire order.
class Writer {
  public:
    explicit Writer(std::uint8_t* out) : p_(out) {}
    void u8(std::uint8_t v) { wire::put_u8(take(1), v); }
    void i8(std::int8_t v) { wire::put_i8(take(1), v); }
    void u16(std::uint16_t v) { wire::put_u16(take(2), v); }
    void u32(std::uint32_t v) { wire::put_u32(take(4), v); }
    void i32(std::int32_t v) { wire::put_i32(take(4), v); }
    void u64(std::uint64_t v) { wire::put_u64(take(8), v); }
    void i64(std::int64_t v) { wire::put_i64(take(8), v); }
    void f32(float v) { wire::put_f32(take(4), v); }
    template <std::size_t N>
    void f32s(const std::array<float, N>& v) {
        for (float x : v) f32(x);
    }

  private:
    std::uint8_t* take(std::size_t n) {
        std::uint8_t* at = p_;
        p_ += n;
        return at;
    }
    std::uint8_t* p_;
};

class Reader {
  public:
    explicit Reader(const std::uint8_t* in) : p_(in) {}
    std::uint8_t u8() { return wire::get_u8(take(1)); }
    std::int8_t i8() { return wire::get_i8(take(1)); }
    std::uint16_t u16() { return wire::get_u16(take(2)); }
    std::uint32_t u32() { return wire::get_u32(take(4)); }
    std::int32_t i32() { return wire::get_i32(take(4)); }
    std::uint64_t u64() { return wire::get_u64(take(8)); }
    std::int64_t i64() { return wire::get_i64(take(8)); }
    float f32() { return wire::get_f32(take(4)); }
    template <std::size_t N>
    void f32s(std::array<float, N>& v) {
        for (float& x : v) x = f32();
    }

  private:
    const std::uint8_t* take(std::size_t n) {
        const std::uint8_t* at = p_;
        p_ += n;
        return at;
    }
    const std::uint8_t* p_;
};

void write_setpoint_head(Writer& w, const LocalNedSetpoint& s) {
    w.u32(s.time_boot_ms);
    for (float v : {s.x, s.y, s.z, s.vx, s.vy, s.vz, s.afx, s.afy, s.afz, s.yaw, s.yaw_rate}) {
        w.f32(v);
    }
    w.u16(s.type_mask);
}

LocalNedSetpoint read_setpoint_head(Reader& r) {
    LocalNedSetpoint s;
    s.time_boot_ms = r.u32();
    for (float* v :
         {&s.x, &s.y, &s.z, &s.vx, &s.vy, &s.vz, &s.afx, &s.afy, &s.afz, &s.yaw, &s.yaw_rate}) {
        *v = r.f32();
    }
    s.type_mask = r.u16();
    return s;
}

}  // namespace

void Heartbeat::encode(std::uint8_t* payload) const {
    Writer w(payload);
    w.u32(custom_mode);
    w.u8(type);
    w.u8(autopilot);
    w.u8(base_mode);
    w.u8(system_status);
    w.u8(mavlink_version);
}
Heartbeat Heartbeat::decode(const std::uint8_t* payload) {
    Reader r(payload);
    Heartbeat m;
    m.custom_mode = r.u32();
    m.type = r.u8();
    m.autopilot = r.u8();
    m.base_mode = r.u8();
    m.system_status = r.u8();
    m.mavlink_version = r.u8();
    return m;
}

void SystemTime::encode(std::uint8_t* payload) const {
    Writer w(payload);
    w.u64(time_unix_usec);
    w.u32(time_boot_ms);
}
SystemTime SystemTime::decode(const std::uint8_t* payload) {
    Reader r(payload);
    SystemTime m;
    m.time_unix_usec = r.u64();
    m.time_boot_ms = r.u32();
    return m;
}

void AttitudeQuaternion::encode(std::uint8_t* payload) const {
    Writer w(payload);
    w.u32(time_boot_ms);
    for (float v : {q1, q2, q3, q4, rollspeed, pitchspeed, yawspeed}) w.f32(v);
    w.f32s(repr_offset_q);
}
AttitudeQuaternion AttitudeQuaternion::decode(const std::uint8_t* payload) {
    Reader r(payload);
    AttitudeQuaternion m;
    m.time_boot_ms = r.u32();
    for (float* v : {&m.q1, &m.q2, &m.q3, &m.q4, &m.rollspeed, &m.pitchspeed, &m.yawspeed}) {
        *v = r.f32();
    }
    r.f32s(m.repr_offset_q);
    return m;
}

void LocalPositionNed::encode(std::uint8_t* payload) const {
    Writer w(payload);
    w.u32(time_boot_ms);
    for (float v : {x, y, z, vx, vy, vz}) w.f32(v);
}
LocalPositionNed LocalPositionNed::decode(const std::uint8_t* payload) {
    Reader r(payload);
    LocalPositionNed m;
    m.time_boot_ms = r.u32();
    for (float* v : {&m.x, &m.y, &m.z, &m.vx, &m.vy, &m.vz}) *v = r.f32();
    return m;
}

void CommandLong::encode(std::uint8_t* payload) const {
    Writer w(payload);
    w.f32s(param);
    w.u16(command);
    w.u8(target_system);
    w.u8(target_component);
    w.u8(confirmation);
}
CommandLong CommandLong::decode(const std::uint8_t* payload) {
    Reader r(payload);
    CommandLong m;
    r.f32s(m.param);
    m.command = r.u16();
    m.target_system = r.u8();
    m.target_component = r.u8();
    m.confirmation = r.u8();
    return m;
}

void CommandAck::encode(std::uint8_t* payload) const {
    Writer w(payload);
    w.u16(command);
    w.u8(result);
    w.u8(progress);
    w.i32(result_param2);
    w.u8(target_system);
    w.u8(target_component);
}
CommandAck CommandAck::decode(const std::uint8_t* payload) {
    Reader r(payload);
    CommandAck m;
    m.command = r.u16();
    m.result = r.u8();
    m.progress = r.u8();
    m.result_param2 = r.i32();
    m.target_system = r.u8();
    m.target_component = r.u8();
    return m;
}

void SetPositionTargetLocalNed::encode(std::uint8_t* payload) const {
    Writer w(payload);
    write_setpoint_head(w, setpoint);
    w.u8(target_system);
    w.u8(target_component);
    w.u8(setpoint.coordinate_frame);
}
SetPositionTargetLocalNed SetPositionTargetLocalNed::decode(const std::uint8_t* payload) {
    Reader r(payload);
    SetPositionTargetLocalNed m;
    m.setpoint = read_setpoint_head(r);
    m.target_system = r.u8();
    m.target_component = r.u8();
    m.setpoint.coordinate_frame = r.u8();
    return m;
}

void PositionTargetLocalNed::encode(std::uint8_t* payload) const {
    Writer w(payload);
    write_setpoint_head(w, setpoint);
    w.u8(setpoint.coordinate_frame);
}
PositionTargetLocalNed PositionTargetLocalNed::decode(const std::uint8_t* payload) {
    Reader r(payload);
    PositionTargetLocalNed m;
    m.setpoint = read_setpoint_head(r);
    m.setpoint.coordinate_frame = r.u8();
    return m;
}

void Timesync::encode(std::uint8_t* payload) const {
    Writer w(payload);
    w.i64(tc1);
    w.i64(ts1);
    w.u8(target_system);
    w.u8(target_component);
}
Timesync Timesync::decode(const std::uint8_t* payload) {
    Reader r(payload);
    Timesync m;
    m.tc1 = r.i64();
    m.ts1 = r.i64();
    m.target_system = r.u8();
    m.target_component = r.u8();
    return m;
}

void Statustext::set_text(const char* message) {
    text.fill('\0');
    for (std::size_t i = 0; i < kTextLength && message != nullptr && message[i] != '\0'; ++i) {
        text[i] = message[i];
    }
}
void Statustext::encode(std::uint8_t* payload) const {
    Writer w(payload);
    w.u8(severity);
    for (char c : text) w.u8(static_cast<std::uint8_t>(c));
    w.u16(id);
    w.u8(chunk_seq);
}
Statustext Statustext::decode(const std::uint8_t* payload) {
    Reader r(payload);
    Statustext m;
    m.severity = r.u8();
    for (char& c : m.text) c = static_cast<char>(r.u8());
    m.id = r.u16();
    m.chunk_seq = r.u8();
    return m;
}

void Odometry::encode(std::uint8_t* payload) const {
    Writer w(payload);
    w.u64(time_usec);
    for (float v : {x, y, z}) w.f32(v);
    w.f32s(q);
    for (float v : {vx, vy, vz, rollspeed, pitchspeed, yawspeed}) w.f32(v);
    w.f32s(pose_covariance);
    w.f32s(velocity_covariance);
    w.u8(frame_id);
    w.u8(child_frame_id);
    w.u8(reset_counter);
    w.u8(estimator_type);
    w.i8(quality);
}
Odometry Odometry::decode(const std::uint8_t* payload) {
    Reader r(payload);
    Odometry m;
    m.time_usec = r.u64();
    for (float* v : {&m.x, &m.y, &m.z}) *v = r.f32();
    r.f32s(m.q);
    for (float* v : {&m.vx, &m.vy, &m.vz, &m.rollspeed, &m.pitchspeed, &m.yawspeed}) *v = r.f32();
    r.f32s(m.pose_covariance);
    r.f32s(m.velocity_covariance);
    m.frame_id = r.u8();
    m.child_frame_id = r.u8();
    m.reset_counter = r.u8();
    m.estimator_type = r.u8();
    m.quality = r.i8();
    return m;
}

}  // namespace kestrel::link
