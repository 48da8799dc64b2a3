// A scripted flight controller for the driver tests: speaks MAVLink 2 over the far side of a
// hal::FakeUart. PX4-like by default (heartbeats, ODOMETRY at the requested interval, offboard
// only while setpoints stream, back to hold when they stop for 1 s, COMMAND_ACKs, TIMESYNC
// answers) or ArduCopter-like (LOCAL_POSITION_NED + ATTITUDE_QUATERNION, GUIDED, NAV_TAKEOFF).
// Scripting hooks: reboot, silence, estimator reset, pilot mode switch, dropped commands.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "hal/fakes.hpp"
#include "link/autopilot_driver_modes.hpp"
#include "link/mavlink_frame.hpp"
#include "link/mavlink_messages.hpp"
#include "link/mavlink_parser.hpp"

namespace kestrel::link::test {

template <std::size_t Capacity>
class FakeAutopilot final : public FrameSink {
  public:
    FakeAutopilot(hal::FakeUart<Capacity>& uart, AutopilotType type, Timestamp boot_local)
        : uart_(uart), type_(type), boot_local_(boot_local) {
        custom_mode_ = custom_mode_for(type, hal::FlightMode::kManual);
    }

    // Reads what the driver wrote, answers, and sends whatever is due at local time `now`.
    void step(Timestamp now) {
        now_ = now;
        std::uint8_t buffer[512];
        std::size_t n = 0;
        while ((n = uart_.drain(buffer, sizeof buffer)) > 0) {
            if (!silent_) parser_.parse(buffer, n, *this);
        }
        if (silent_) return;
        if (type_ == AutopilotType::kPx4 && custom_mode_ == px4::kOffboard &&
            now - last_setpoint_ >= Duration::from_ms(1000)) {
            custom_mode_ = px4::kHold;  // COM_OF_LOSS_T expired
        }
        if (due(last_heartbeat_, Duration::from_ms(1000), heartbeat_started_)) send_heartbeat();
        if (odometry_interval_us > 0 &&
            due(last_odometry_, Duration::from_us(odometry_interval_us), odometry_started_)) {
            send_odometry();
        }
        if (attitude_interval_us > 0 &&
            due(last_attitude_, Duration::from_us(attitude_interval_us), attitude_started_)) {
            send_attitude();
        }
        if (position_interval_us > 0 &&
            due(last_position_, Duration::from_us(position_interval_us), position_started_)) {
            send_local_position();
        }
    }

    void on_frame(const Frame& frame) override {
        if (frame.is<Heartbeat>()) {
            ++driver_heartbeats;
            driver_heartbeat = frame.as<Heartbeat>();
            driver_sysid = frame.sysid;
            driver_compid = frame.compid;
        } else if (frame.is<SetPositionTargetLocalNed>()) {
            ++setpoints_received;
            last_setpoint = frame.as<SetPositionTargetLocalNed>();
            last_setpoint_ = now_;
        } else if (frame.is<CommandLong>()) {
            on_command(frame.as<CommandLong>());
        } else if (frame.is<Timesync>()) {
            const Timesync m = frame.as<Timesync>();
            if (m.tc1 == 0) {
                Timesync reply;
                reply.tc1 = boot_us() * 1000;
                reply.ts1 = m.ts1;
                send(reply);
            }
        } else if (frame.is<Statustext>()) {
            const Statustext m = frame.as<Statustext>();
            status_texts.emplace_back(m.text.data(),
                                      strnlen(m.text.data(), Statustext::kTextLength));
        }
    }

    // --- scripting ---
    void reboot() {
        encoder_.set_next_sequence(0);
        boot_local_ = now_;
        odometry_interval_us = attitude_interval_us = position_interval_us = 0;
        custom_mode_ = custom_mode_for(type_, hal::FlightMode::kManual);
        armed_ = false;
        heartbeat_started_ = odometry_started_ = attitude_started_ = position_started_ = false;
        ++reboots;
    }
    void set_silent(bool silent) { silent_ = silent; }
    void estimator_reset() { ++reset_counter_; }
    void pilot_set_mode(std::uint32_t custom_mode) { custom_mode_ = custom_mode; }
    void drop_commands(int count) { drop_commands_ = count; }
    void set_ack_without_mode_change(bool on) { ack_without_mode_change_ = on; }

    std::uint32_t custom_mode() const { return custom_mode_; }
    bool armed() const { return armed_; }
    std::int64_t boot_us() const { return (now_ - boot_local_).us(); }
    int commands_with_id(std::uint16_t id) const {
        int n = 0;
        for (const CommandLong& c : commands) n += c.command == id ? 1 : 0;
        return n;
    }

    // Vehicle truth, in wire frames.
    Eigen::Vector3d position_ned = Eigen::Vector3d::Zero();
    Eigen::Vector3d velocity_ned = Eigen::Vector3d::Zero();
    Eigen::Quaterniond q_ned_frd = Eigen::Quaterniond::Identity();
    Eigen::Vector3d rates_frd = Eigen::Vector3d::Zero();
    std::uint8_t odometry_child_frame = mav::kFrameBodyFrd;  // 12: older PX4; 1: newer

    // What it saw and did.
    std::int64_t odometry_interval_us = 0, attitude_interval_us = 0, position_interval_us = 0;
    int driver_heartbeats = 0;
    Heartbeat driver_heartbeat;
    std::uint8_t driver_sysid = 0, driver_compid = 0;
    int setpoints_received = 0;
    int setpoints_before_offboard_request = -1;
    SetPositionTargetLocalNed last_setpoint;
    std::vector<CommandLong> commands;
    std::vector<std::string> status_texts;
    float takeoff_height = 0.0F;
    int reboots = 0;

  private:
    bool due(Timestamp& last, Duration period, bool& started) {
        if (started && now_ - last < period) return false;
        last = started ? last + period : now_;
        if (now_ - last >= period) last = now_;  // do not burst after a pause
        started = true;
        return true;
    }
    template <typename Message>
    void send(const Message& m) {
        std::uint8_t frame[kMaxFrameLength];
        const Result<std::size_t> n = encoder_.encode(m, frame, sizeof frame);
        if (n.ok()) uart_.feed(frame, n.value());
    }
    void ack(std::uint16_t command, std::uint8_t result) {
        CommandAck a;
        a.command = command;
        a.result = result;
        a.target_system = 1;
        a.target_component = 191;
        send(a);
    }
    bool setpoints_flowing() const {
        return setpoints_received > 0 && now_ - last_setpoint_ < Duration::from_ms(500);
    }
    void on_command(const CommandLong& c) {
        commands.push_back(c);
        if (drop_commands_ > 0) {
            --drop_commands_;
            return;
        }
        const bool px4 = type_ == AutopilotType::kPx4;
        switch (c.command) {
            case mav::kCmdSetMessageInterval: {
                const auto id = static_cast<std::uint32_t>(c.param[0]);
                const auto interval = static_cast<std::int64_t>(c.param[1]);
                if (px4 && id == Odometry::kId)
                    odometry_interval_us = interval;
                else if (!px4 && id == AttitudeQuaternion::kId)
                    attitude_interval_us = interval;
                else if (!px4 && id == LocalPositionNed::kId)
                    position_interval_us = interval;
                else
                    return ack(c.command, mav::kResultUnsupported);
                return ack(c.command, mav::kResultAccepted);
            }
            case mav::kCmdDoSetMode: {
                std::uint32_t wanted = 0;
                if (px4) {
                    const auto main_mode = static_cast<std::uint8_t>(c.param[1]);
                    const auto sub_mode = static_cast<std::uint8_t>(c.param[2]);
                    wanted = px4_custom_mode(main_mode, sub_mode);
                    if (main_mode == px4::kMainOffboard) {
                        if (setpoints_before_offboard_request < 0) {
                            setpoints_before_offboard_request = setpoints_received;
                        }
                        if (!setpoints_flowing()) return ack(c.command, mav::kResultDenied);
                    }
                } else {
                    wanted = static_cast<std::uint32_t>(c.param[1]);
                }
                if (!ack_without_mode_change_) custom_mode_ = wanted;
                return ack(c.command, mav::kResultAccepted);
            }
            case mav::kCmdComponentArmDisarm:
                armed_ = c.param[0] > 0.5F;
                return ack(c.command, mav::kResultAccepted);
            case mav::kCmdNavLand:
                custom_mode_ = custom_mode_for(type_, hal::FlightMode::kLand);
                return ack(c.command, mav::kResultAccepted);
            case mav::kCmdNavTakeoff:
                if (!armed_ || (!px4 && custom_mode_ != copter::kGuided)) {
                    return ack(c.command, mav::kResultFailed);
                }
                takeoff_height = c.param[6];
                return ack(c.command, mav::kResultAccepted);
            default:
                return ack(c.command, mav::kResultUnsupported);
        }
    }
    void send_heartbeat() {
        Heartbeat hb;
        hb.custom_mode = custom_mode_;
        hb.type = mav::kTypeQuadrotor;
        hb.autopilot =
            type_ == AutopilotType::kPx4 ? mav::kAutopilotPx4 : mav::kAutopilotArduPilotMega;
        hb.base_mode = static_cast<std::uint8_t>(mav::kModeFlagCustomModeEnabled |
                                                 (armed_ ? mav::kModeFlagSafetyArmed : 0));
        hb.system_status = armed_ ? mav::kStateActive : mav::kStateStandby;
        send(hb);
    }
    void send_odometry() {
        Odometry m;
        m.time_usec = static_cast<std::uint64_t>(boot_us());
        m.x = static_cast<float>(position_ned.x());
        m.y = static_cast<float>(position_ned.y());
        m.z = static_cast<float>(position_ned.z());
        const Eigen::Quaterniond q = q_ned_frd.normalized();
        m.q = {static_cast<float>(q.w()), static_cast<float>(q.x()), static_cast<float>(q.y()),
               static_cast<float>(q.z())};
        const Eigen::Vector3d v = odometry_child_frame == mav::kFrameBodyFrd
                                      ? Eigen::Vector3d(q.conjugate() * velocity_ned)
                                      : velocity_ned;
        m.vx = static_cast<float>(v.x());
        m.vy = static_cast<float>(v.y());
        m.vz = static_cast<float>(v.z());
        m.rollspeed = static_cast<float>(rates_frd.x());
        m.pitchspeed = static_cast<float>(rates_frd.y());
        m.yawspeed = static_cast<float>(rates_frd.z());
        m.frame_id = mav::kFrameLocalNed;
        m.child_frame_id = odometry_child_frame;
        m.reset_counter = reset_counter_;
        send(m);
    }
    void send_attitude() {
        AttitudeQuaternion m;
        m.time_boot_ms = static_cast<std::uint32_t>(boot_us() / 1000);
        const Eigen::Quaterniond q = q_ned_frd.normalized();
        m.q1 = static_cast<float>(q.w());
        m.q2 = static_cast<float>(q.x());
        m.q3 = static_cast<float>(q.y());
        m.q4 = static_cast<float>(q.z());
        m.rollspeed = static_cast<float>(rates_frd.x());
        m.pitchspeed = static_cast<float>(rates_frd.y());
        m.yawspeed = static_cast<float>(rates_frd.z());
        send(m);
    }
    void send_local_position() {
        LocalPositionNed m;
        m.time_boot_ms = static_cast<std::uint32_t>(boot_us() / 1000);
        m.x = static_cast<float>(position_ned.x());
        m.y = static_cast<float>(position_ned.y());
        m.z = static_cast<float>(position_ned.z());
        m.vx = static_cast<float>(velocity_ned.x());
        m.vy = static_cast<float>(velocity_ned.y());
        m.vz = static_cast<float>(velocity_ned.z());
        send(m);
    }

    hal::FakeUart<Capacity>& uart_;
    AutopilotType type_;
    Timestamp boot_local_;
    Timestamp now_;
    FrameEncoder encoder_{1, 1};
    FrameParser<4> parser_;
    std::uint32_t custom_mode_ = 0;
    bool armed_ = false;
    bool silent_ = false;
    int drop_commands_ = 0;
    bool ack_without_mode_change_ = false;
    std::uint8_t reset_counter_ = 0;
    Timestamp last_setpoint_;
    Timestamp last_heartbeat_, last_odometry_, last_attitude_, last_position_;
    bool heartbeat_started_ = false, odometry_started_ = false, attitude_started_ = false,
         position_started_ = false;
};

}  // namespace kestrel::link::test
