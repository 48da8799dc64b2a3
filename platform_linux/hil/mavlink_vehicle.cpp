#include "platform_linux/hil/mavlink_vehicle.hpp"

#include <cmath>

#include "link/autopilot_driver_modes.hpp"
#include "link/frames.hpp"

namespace kestrel::hil {

namespace {
namespace mav = link::mav;
namespace px4 = link::px4;

constexpr std::uint16_t kTypeMaskIgnoreYawRate = 0x0800;

std::uint32_t px4_mode_of(hal::FlightMode mode) {
    switch (mode) {
        case hal::FlightMode::kOffboard:
            return px4::kOffboard;
        case hal::FlightMode::kLand:
            return px4::kLand;
        case hal::FlightMode::kManual:
            return link::px4_custom_mode(px4::kMainPosctl, 0);
        case hal::FlightMode::kHold:
        case hal::FlightMode::kUnknown:
            break;
    }
    return px4::kHold;
}

Eigen::Vector3d ned(float x, float y, float z) {
    return link::ned_to_enu(Eigen::Vector3d(x, y, z));
}
}  // namespace

MavlinkVehicle::MavlinkVehicle(sim::SimAutopilot& autopilot, hal::Uart& uart,
                               const MavlinkVehicleConfig& config)
    : autopilot_(autopilot),
      uart_(uart),
      config_(config),
      encoder_(config.system_id, config.component_id) {}

void MavlinkVehicle::receive(Timestamp now) {
    now_ = now;
    std::uint8_t chunk[1024];
    while (true) {
        const hal::UartTransfer t = uart_.read(chunk, sizeof chunk);
        if (t.bytes == 0) break;
        stats_.bytes_received += t.bytes;
        parser_.parse(chunk, t.bytes, *this);
    }
    track_mode();
}

void MavlinkVehicle::transmit(Timestamp now) {
    now_ = now;
    track_mode();
    if (!heartbeat_started_ || now >= next_heartbeat_) {
        next_heartbeat_ = heartbeat_started_ ? next_heartbeat_ + config_.heartbeat_period
                                             : now + config_.heartbeat_period;
        heartbeat_started_ = true;
        send_heartbeat();
    }
    if (odometry_interval_us_ > 0 && now >= next_odometry_) {
        next_odometry_ = next_odometry_ + Duration::from_us(odometry_interval_us_);
        if (next_odometry_ <= now) next_odometry_ = now + Duration::from_us(odometry_interval_us_);
        send_odometry();
    }
}

void MavlinkVehicle::track_mode() {
    const hal::FlightMode mode = autopilot_.mode();
    if (mode == last_mode_) return;
    if (last_mode_ == hal::FlightMode::kOffboard && mode == hal::FlightMode::kHold &&
        !hold_commanded_) {
        ++stats_.offboard_dropouts;
    }
    if (mode == hal::FlightMode::kOffboard) ++stats_.offboard_entries;
    last_mode_ = mode;
}

void MavlinkVehicle::on_frame(const link::Frame& frame) {
    if (frame.is<link::Heartbeat>()) {
        ++stats_.heartbeats_received;
    } else if (frame.is<link::SetPositionTargetLocalNed>()) {
        on_setpoint(frame.as<link::SetPositionTargetLocalNed>());
    } else if (frame.is<link::CommandLong>()) {
        on_command(frame.as<link::CommandLong>());
    } else if (frame.is<link::Timesync>()) {
        const link::Timesync m = frame.as<link::Timesync>();
        if (m.tc1 == 0) {  // a request: answer with our boot time
            link::Timesync reply;
            reply.tc1 = autopilot_.now().us() * 1000;
            reply.ts1 = m.ts1;
            reply.target_system = frame.sysid;
            reply.target_component = frame.compid;
            send(reply);
            ++stats_.timesync_answers;
        }
    }
}

void MavlinkVehicle::on_setpoint(const link::SetPositionTargetLocalNed& m) {
    const link::LocalNedSetpoint& s = m.setpoint;
    if (s.coordinate_frame != mav::kFrameLocalNed) {
        ++stats_.setpoints_rejected;
        return;
    }
    hal::Setpoint sp;
    sp.stamp = now_;
    sp.position = ned(s.x, s.y, s.z);
    sp.velocity = ned(s.vx, s.vy, s.vz);
    sp.acceleration = ned(s.afx, s.afy, s.afz);
    sp.yaw = link::ned_yaw_to_enu(s.yaw);
    sp.yaw_rate =
        (s.type_mask & kTypeMaskIgnoreYawRate) ? 0.0 : link::ned_yaw_rate_to_enu(s.yaw_rate);
    if (autopilot_.send_setpoint(sp) != Status::kOk) {
        ++stats_.setpoints_rejected;
        return;
    }
    ++stats_.setpoints_received;
}

std::uint8_t MavlinkVehicle::result_of(Status status) {
    if (status == Status::kOk) return mav::kResultAccepted;
    ++stats_.commands_denied;
    return status == Status::kInvalidArgument ? mav::kResultFailed : mav::kResultDenied;
}

std::uint8_t MavlinkVehicle::set_mode(const link::CommandLong& c) {
    const auto main_mode = static_cast<std::uint8_t>(c.param[1]);
    const auto sub_mode = static_cast<std::uint8_t>(c.param[2]);
    if (main_mode == px4::kMainOffboard) {
        ++stats_.offboard_requests;
        const Status s = autopilot_.command(hal::AutopilotCommand::kEnterOffboard);
        if (s != Status::kOk) {
            ++stats_.offboard_denied;
        } else if (stats_.offboard_entries == 0 &&
                   autopilot_.mode() == hal::FlightMode::kOffboard) {
            stats_.offboard_via_handshake =
                stats_.heartbeats_received > 0 && stats_.stream_requests > 0;
            stats_.setpoints_before_offboard = stats_.setpoints_received;
        }
        hold_commanded_ = false;
        return result_of(s);
    }
    if (main_mode == px4::kMainAuto && sub_mode == px4::kSubAutoLoiter) {
        hold_commanded_ = true;
        return result_of(autopilot_.command(hal::AutopilotCommand::kHold));
    }
    if (main_mode == px4::kMainAuto && sub_mode == px4::kSubAutoLand) {
        hold_commanded_ = true;
        return result_of(autopilot_.command(hal::AutopilotCommand::kLand));
    }
    if (main_mode == px4::kMainAuto && sub_mode == px4::kSubAutoTakeoff) {
        return result_of(
            autopilot_.command(hal::AutopilotCommand::kTakeoff, config_.mis_takeoff_alt_m));
    }
    ++stats_.commands_unsupported;
    return mav::kResultUnsupported;
}

void MavlinkVehicle::on_command(const link::CommandLong& c) {
    ++stats_.commands_received;
    if (c.target_system != config_.system_id && c.target_system != 0) return;  // not ours
    std::uint8_t result = mav::kResultUnsupported;
    switch (c.command) {
        case mav::kCmdSetMessageInterval: {
            ++stats_.stream_requests;
            const auto id = static_cast<std::uint32_t>(c.param[0]);
            const double interval = c.param[1];
            if (id != link::Odometry::kId || !std::isfinite(interval)) {
                ++stats_.commands_unsupported;
                break;
            }
            // -1 stops the stream, 0 is the default rate (PX4: 30 Hz for ODOMETRY).
            odometry_interval_us_ = interval < 0    ? 0
                                    : interval == 0 ? 33333
                                                    : static_cast<std::int64_t>(interval);
            next_odometry_ = now_;
            result = mav::kResultAccepted;
            break;
        }
        case mav::kCmdDoSetMode:
            result = set_mode(c);
            break;
        case mav::kCmdComponentArmDisarm:
            result = result_of(autopilot_.command(
                c.param[0] > 0.5F ? hal::AutopilotCommand::kArm : hal::AutopilotCommand::kDisarm));
            break;
        case mav::kCmdNavTakeoff: {
            const double alt = std::isfinite(c.param[6]) ? c.param[6] : config_.mis_takeoff_alt_m;
            result = result_of(autopilot_.command(hal::AutopilotCommand::kTakeoff, alt));
            break;
        }
        case mav::kCmdNavLand:
            hold_commanded_ = true;
            result = result_of(autopilot_.command(hal::AutopilotCommand::kLand));
            break;
        default:
            ++stats_.commands_unsupported;
            break;
    }
    ack(c.command, result);
    track_mode();
}

void MavlinkVehicle::ack(std::uint16_t command, std::uint8_t result) {
    link::CommandAck a;
    a.command = command;
    a.result = result;
    a.target_system = 0;  // any companion
    a.target_component = 0;
    send(a);
}

void MavlinkVehicle::send_heartbeat() {
    link::Heartbeat hb;
    hb.custom_mode = px4_mode_of(autopilot_.mode());
    hb.type = mav::kTypeQuadrotor;
    hb.autopilot = mav::kAutopilotPx4;
    const bool armed = autopilot_.armed();
    hb.base_mode = static_cast<std::uint8_t>(mav::kModeFlagCustomModeEnabled |
                                             (armed ? mav::kModeFlagSafetyArmed : 0));
    hb.system_status = armed ? mav::kStateActive : mav::kStateStandby;
    send(hb);
}

void MavlinkVehicle::send_odometry() {
    const sim::Vehicle& v = autopilot_.vehicle();
    link::Odometry m;
    m.time_usec = static_cast<std::uint64_t>(v.time().us());
    const Eigen::Vector3d p = link::enu_to_ned(v.position() + autopilot_.estimator_offset());
    m.x = static_cast<float>(p.x());
    m.y = static_cast<float>(p.y());
    m.z = static_cast<float>(p.z());
    const Eigen::Quaterniond q = link::enu_flu_to_ned_frd(v.orientation());
    m.q = link::to_wire_quaternion(q);
    const Eigen::Vector3d body_v = q.conjugate() * link::enu_to_ned(v.velocity());
    m.vx = static_cast<float>(body_v.x());
    m.vy = static_cast<float>(body_v.y());
    m.vz = static_cast<float>(body_v.z());
    const Eigen::Vector3d rates = link::flu_to_frd(v.angular_rate());
    m.rollspeed = static_cast<float>(rates.x());
    m.pitchspeed = static_cast<float>(rates.y());
    m.yawspeed = static_cast<float>(rates.z());
    m.pose_covariance[0] = NAN;  // unknown, as PX4 sends when it has none
    m.velocity_covariance[0] = NAN;
    m.frame_id = mav::kFrameLocalNed;
    m.child_frame_id = mav::kFrameBodyFrd;
    send(m);
    ++stats_.odometry_sent;
}

template <typename Message>
void MavlinkVehicle::send(const Message& m) {
    std::uint8_t frame[link::kMaxFrameLength];
    const Result<std::size_t> n = encoder_.encode(m, frame, sizeof frame);
    if (!n.ok()) return;
    std::size_t done = 0;
    while (done < n.value()) {
        const hal::UartTransfer t = uart_.write(frame + done, n.value() - done);
        if (t.bytes == 0) break;
        done += t.bytes;
    }
    if (done < n.value())
        ++stats_.tx_dropped;
    else
        ++stats_.frames_sent;
}

}  // namespace kestrel::hil
