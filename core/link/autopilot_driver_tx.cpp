// The sending half of AutopilotDriver: setpoints, commands with their retries, STATUSTEXT and
// the transmit buffer.
#include <cmath>
#include <cstring>
#include <limits>

#include "link/autopilot_driver.hpp"
#include "link/frames.hpp"

namespace kestrel::link {
namespace {

constexpr std::size_t kWriteChunk = 256;
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

bool is_mode_kind(std::uint8_t kind) {
    const auto c = static_cast<hal::AutopilotCommand>(kind);
    return c == hal::AutopilotCommand::kEnterOffboard || c == hal::AutopilotCommand::kHold ||
           c == hal::AutopilotCommand::kLand;
}
bool is_arming_kind(std::uint8_t kind) {
    const auto c = static_cast<hal::AutopilotCommand>(kind);
    return c == hal::AutopilotCommand::kArm || c == hal::AutopilotCommand::kDisarm;
}

}  // namespace

bool AutopilotDriver::stream_flowing(Timestamp now) const {
    return setpoint_streaming_ && now - last_setpoint_ < config_.setpoint_timeout;
}

Status AutopilotDriver::send_setpoint(const hal::Setpoint& sp) {
    const Timestamp now = clock_.now();
    if (!sp.position.allFinite() || !sp.velocity.allFinite() || !sp.acceleration.allFinite() ||
        !std::isfinite(sp.yaw) || !std::isfinite(sp.yaw_rate)) {
        ++counters_.setpoints_rejected;
        return Status::kNotFinite;
    }
    SetPositionTargetLocalNed m;
    m.target_system = config_.target_system;
    m.target_component = config_.target_component;
    LocalNedSetpoint& s = m.setpoint;
    s.time_boot_ms = static_cast<std::uint32_t>(static_cast<std::uint64_t>(now.us() / 1000));
    const Eigen::Vector3d p = enu_to_ned(sp.position);
    const Eigen::Vector3d v = enu_to_ned(sp.velocity);
    const Eigen::Vector3d a = enu_to_ned(sp.acceleration);
    s.x = static_cast<float>(p.x());
    s.y = static_cast<float>(p.y());
    s.z = static_cast<float>(p.z());
    s.vx = static_cast<float>(v.x());
    s.vy = static_cast<float>(v.y());
    s.vz = static_cast<float>(v.z());
    s.afx = static_cast<float>(a.x());
    s.afy = static_cast<float>(a.y());
    s.afz = static_cast<float>(a.z());
    s.yaw = static_cast<float>(enu_yaw_to_ned(sp.yaw));
    s.yaw_rate = static_cast<float>(enu_yaw_rate_to_ned(sp.yaw_rate));
    s.type_mask = mav::kTypeMaskIgnoreYawRate;
    s.coordinate_frame = mav::kFrameLocalNed;
    if (!send(m)) return Status::kCapacityExceeded;
    flush();
    ++counters_.setpoints_sent;
    if (!stream_flowing(now)) stream_started_ = now;
    setpoint_streaming_ = true;
    last_setpoint_ = now;
    return connected_ ? Status::kOk : Status::kNotReady;
}

Status AutopilotDriver::command(hal::AutopilotCommand command, double value) {
    const auto kind = static_cast<std::uint8_t>(command);
    if (kind >= kStreamRequestKind) return Status::kInvalidArgument;
    if (!connected_) return Status::kNotReady;
    const bool copter = config_.autopilot == AutopilotType::kArduPilot;
    switch (command) {
        case hal::AutopilotCommand::kArm:
        case hal::AutopilotCommand::kDisarm: {
            const bool arm = command == hal::AutopilotCommand::kArm;
            drop_group(kind);
            return queue_command(kind, mav::kCmdComponentArmDisarm,
                                 {arm ? 1.0F : 0.0F, 0, 0, 0, 0, 0, 0},
                                 arm ? Expect::kArmed : Expect::kDisarmed);
        }
        case hal::AutopilotCommand::kTakeoff: {
            const double height = value == 0.0 ? config_.guided_takeoff_m : value;
            if (!std::isfinite(height) || height <= 0.0 || height > 100.0) {
                return Status::kInvalidArgument;
            }
            if (!armed_) {
                outcomes_[kind] = CommandOutcome::kRefused;
                return Status::kNotReady;
            }
            // ArduCopter: param7 = height above home. PX4: param7 = AMSL altitude, NaN = its own
            // MIS_TAKEOFF_ALT (Kestrel climbs in offboard instead).
            const float altitude = copter ? static_cast<float>(height) : kNaN;
            return queue_command(kind, mav::kCmdNavTakeoff, {0, 0, 0, kNaN, kNaN, kNaN, altitude},
                                 Expect::kAck);
        }
        case hal::AutopilotCommand::kLand:
            return queue_mode(command, hal::FlightMode::kLand);
        case hal::AutopilotCommand::kHold:
            return queue_mode(command, hal::FlightMode::kHold);
        case hal::AutopilotCommand::kEnterOffboard:
            if (!stream_flowing(clock_.now())) {
                outcomes_[kind] = CommandOutcome::kRefused;
                status(mav::kSeverityWarning, "Kestrel: offboard refused, no setpoint stream");
                return Status::kNotReady;
            }
            if (mode_ == hal::FlightMode::kOffboard &&
                requested_mode_ == hal::FlightMode::kOffboard) {
                return Status::kOk;  // already there
            }
            if (!offboard_wanted_) drop_group(kind);
            offboard_wanted_ = true;  // sent by service() once the stream is old enough
            requested_mode_ = hal::FlightMode::kOffboard;
            outcomes_[kind] = CommandOutcome::kPending;
            return Status::kOk;
    }
    return Status::kInvalidArgument;
}

Status AutopilotDriver::queue_mode(hal::AutopilotCommand command, hal::FlightMode mode) {
    const auto kind = static_cast<std::uint8_t>(command);
    drop_group(kind);
    offboard_wanted_ = false;
    requested_mode_ = mode;
    const std::uint32_t expected = custom_mode_for(config_.autopilot, mode);
    if (mode == hal::FlightMode::kLand) {
        return queue_command(kind, mav::kCmdNavLand, {0, 0, 0, kNaN, kNaN, kNaN, kNaN},
                             Expect::kCustomMode, expected);
    }
    std::array<float, 7> p{static_cast<float>(mav::kModeFlagCustomModeEnabled), 0, 0, 0, 0, 0, 0};
    if (config_.autopilot == AutopilotType::kArduPilot) {
        p[1] = static_cast<float>(expected);
    } else {
        p[1] = static_cast<float>((expected >> 16) & 0xFF);  // PX4 main mode
        p[2] = static_cast<float>((expected >> 24) & 0xFF);  // PX4 sub mode
    }
    return queue_command(kind, mav::kCmdDoSetMode, p, Expect::kCustomMode, expected);
}

void AutopilotDriver::service_offboard_request() {
    if (!offboard_wanted_) return;
    const auto kind = static_cast<std::uint8_t>(hal::AutopilotCommand::kEnterOffboard);
    if (!stream_flowing(now_)) {
        offboard_wanted_ = false;
        outcomes_[kind] = CommandOutcome::kRefused;
        status(mav::kSeverityWarning, "Kestrel: offboard refused, setpoint stream stopped");
        return;
    }
    if (now_ - stream_started_ < config_.offboard_prestream) return;
    offboard_wanted_ = false;
    if (queue_mode(hal::AutopilotCommand::kEnterOffboard, hal::FlightMode::kOffboard) !=
        Status::kOk) {
        outcomes_[kind] = CommandOutcome::kRefused;
    }
}

void AutopilotDriver::request_streams() {
    streams_requested_ = true;
    last_stream_request_ = now_;
    ++counters_.stream_requests;
    drop_group(kStreamRequestKind);
    const float interval_us = static_cast<float>(1.0e6 / config_.state_rate_hz);
    if (config_.autopilot == AutopilotType::kPx4) {
        (void)queue_command(kStreamRequestKind, mav::kCmdSetMessageInterval,
                            {static_cast<float>(Odometry::kId), interval_us, 0, 0, 0, 0, 0},
                            Expect::kAck);
    } else {
        (void)queue_command(kStreamRequestKind, mav::kCmdSetMessageInterval,
                            {static_cast<float>(LocalPositionNed::kId), interval_us, 0, 0, 0, 0, 0},
                            Expect::kAck);
        (void)queue_command(
            kStreamRequestKind, mav::kCmdSetMessageInterval,
            {static_cast<float>(AttitudeQuaternion::kId), interval_us, 0, 0, 0, 0, 0},
            Expect::kAck);
    }
}

Status AutopilotDriver::queue_command(std::uint8_t kind, std::uint16_t id,
                                      std::array<float, 7> params, Expect expect,
                                      std::uint32_t expected_custom_mode) {
    // The same request again while one is under way: nothing new to send.
    for (std::size_t i = 0; i < pending_count_; ++i) {
        const PendingCommand& p = pending_[i];
        if (p.kind == kind && p.message.command == id && p.message.param == params)
            return Status::kOk;
    }
    if (pending_count_ == kMaxPendingCommands) return Status::kCapacityExceeded;
    PendingCommand& p = pending_[pending_count_++];
    p = PendingCommand{};
    p.message.param = params;
    p.message.command = id;
    p.message.target_system = config_.target_system;
    p.message.target_component = config_.target_component;
    p.kind = kind;
    p.expect = expect;
    p.expected_custom_mode = expected_custom_mode;
    outcomes_[kind] = CommandOutcome::kPending;
    return Status::kOk;
}

void AutopilotDriver::drop_group(std::uint8_t kind) {
    std::size_t kept = 0;
    for (std::size_t i = 0; i < pending_count_; ++i) {
        const std::uint8_t k = pending_[i].kind;
        const bool same_group = k == kind || (is_mode_kind(k) && is_mode_kind(kind)) ||
                                (is_arming_kind(k) && is_arming_kind(kind));
        if (same_group) {
            outcomes_[k] = CommandOutcome::kSuperseded;
        } else {
            pending_[kept++] = pending_[i];
        }
    }
    pending_count_ = kept;
}

void AutopilotDriver::send_command(PendingCommand& p) {
    if (p.attempts > 0) ++counters_.command_retries;
    p.message.confirmation = static_cast<std::uint8_t>(p.attempts < 255 ? p.attempts : 255);
    if (send(p.message)) ++counters_.commands_sent;
    ++p.attempts;
    p.acked = false;
    p.last_sent = now_;
}

void AutopilotDriver::service_commands() {
    if (pending_count_ == 0) return;
    PendingCommand& p = pending_[0];
    if (p.attempts == 0) {
        send_command(p);
        return;
    }
    const Duration wait = p.acked ? config_.mode_confirm_timeout : config_.command_retry_interval;
    if (now_ - p.last_sent < wait) return;
    if (p.attempts <= config_.command_retries) {
        send_command(p);
    } else {
        finish_front(CommandOutcome::kTimedOut);
    }
}

void AutopilotDriver::finish_front(CommandOutcome outcome) {
    if (pending_count_ == 0) return;
    const PendingCommand done = pending_[0];
    for (std::size_t i = 1; i < pending_count_; ++i) pending_[i - 1] = pending_[i];
    --pending_count_;
    outcomes_[done.kind] = outcome;
    if (outcome == CommandOutcome::kAccepted) return;
    ++counters_.commands_failed;
    static constexpr const char* kNames[kCommandKinds] = {
        "arm", "disarm", "takeoff", "land", "offboard", "hold", "stream request"};
    status(mav::kSeverityError, "Kestrel: ", kNames[done.kind],
           outcome == CommandOutcome::kRejected ? " rejected" : " timed out");
    if (done.kind == static_cast<std::uint8_t>(hal::AutopilotCommand::kEnterOffboard)) {
        requested_mode_ = hal::FlightMode::kUnknown;
    }
}

void AutopilotDriver::on_command_ack(const CommandAck& m) {
    if (pending_count_ == 0 || pending_[0].attempts == 0 ||
        m.command != pending_[0].message.command ||
        (m.target_system != 0 && m.target_system != config_.system_id)) {
        ++counters_.acks_unmatched;
        return;
    }
    PendingCommand& p = pending_[0];
    if (m.result == mav::kResultInProgress) {
        p.acked = true;
        p.last_sent = now_;  // still working: wait a confirmation period from now
        return;
    }
    if (m.result != mav::kResultAccepted) {
        finish_front(CommandOutcome::kRejected);
        return;
    }
    if (p.expect == Expect::kAck) {
        finish_front(CommandOutcome::kAccepted);
        return;
    }
    p.acked = true;
    confirm_from_heartbeat();  // the heartbeat may already show it
}

void AutopilotDriver::confirm_from_heartbeat() {
    if (pending_count_ == 0 || pending_[0].attempts == 0 || !have_heartbeat_) return;
    const PendingCommand& p = pending_[0];
    const bool confirmed =
        (p.expect == Expect::kCustomMode && custom_mode_ == p.expected_custom_mode) ||
        (p.expect == Expect::kArmed && armed_) || (p.expect == Expect::kDisarmed && !armed_);
    // A mode is confirmed by a heartbeat after the request, never by the ACK alone.
    if (confirmed && p.acked) finish_front(CommandOutcome::kAccepted);
}

CommandOutcome AutopilotDriver::outcome(hal::AutopilotCommand command) const {
    const auto kind = static_cast<std::size_t>(command);
    return kind < kCommandKinds ? outcomes_[kind] : CommandOutcome::kNone;
}

Status AutopilotDriver::send_status_text(std::uint8_t severity, const char* text) {
    if (severity > 7 || text == nullptr) return Status::kInvalidArgument;
    Statustext m;
    m.severity = severity;
    m.set_text(text);
    if (!send(m)) return Status::kCapacityExceeded;
    ++counters_.status_texts_sent;
    flush();
    return Status::kOk;
}

void AutopilotDriver::status(std::uint8_t severity, const char* a, const char* b, const char* c) {
    char text[Statustext::kTextLength + 1] = {};
    std::size_t n = 0;
    for (const char* part : {a, b, c}) {
        for (; *part != '\0' && n < Statustext::kTextLength; ++part) text[n++] = *part;
    }
    (void)send_status_text(severity, text);
}

void AutopilotDriver::flush() {
    std::uint8_t chunk[kWriteChunk];
    while (!tx_.empty()) {
        std::size_t n = 0;
        while (n < kWriteChunk && n < tx_.size()) {
            chunk[n] = tx_[n];
            ++n;
        }
        const hal::UartTransfer w = uart_.write(chunk, n);
        if (w.status == hal::UartStatus::kClosed || w.status == hal::UartStatus::kError) {
            ++counters_.uart_errors;
            return;
        }
        for (std::size_t i = 0; i < w.bytes; ++i) tx_.pop_front();
        if (w.bytes < n) return;  // the port is full; the rest goes next time
    }
}

}  // namespace kestrel::link
