#include "link/autopilot_driver.hpp"

#include <cmath>
#include <limits>

#include "link/frames.hpp"

namespace kestrel::link {
namespace {

constexpr Duration kHeartbeatPeriod = Duration::from_ms(1000);
// A boot clock that goes back by more than this means the autopilot restarted.
constexpr std::int64_t kRebootJumpUs = 1000000;
// Mapped stamps older than this before the receive time are implausible.
constexpr Duration kMaxStateAge = Duration::from_ms(1000);
constexpr std::size_t kReadChunk = 256;

std::uint8_t or_default(std::uint8_t id, std::uint8_t fallback) { return id == 0 ? fallback : id; }

LinkConfig sanitized(LinkConfig c) {
    c.system_id = or_default(c.system_id, 1);
    c.component_id = or_default(c.component_id, 191);
    c.target_system = or_default(c.target_system, 1);
    c.target_component = or_default(c.target_component, 1);
    return c;
}

std::int64_t magnitude(std::int64_t v) { return v < 0 ? -v : v; }

bool finite(float a, float b, float c) {
    return std::isfinite(a) && std::isfinite(b) && std::isfinite(c);
}

}  // namespace

const char* to_string(CommandOutcome outcome) {
    switch (outcome) {
        case CommandOutcome::kNone:
            return "none";
        case CommandOutcome::kPending:
            return "pending";
        case CommandOutcome::kAccepted:
            return "accepted";
        case CommandOutcome::kRejected:
            return "rejected";
        case CommandOutcome::kTimedOut:
            return "timed out";
        case CommandOutcome::kRefused:
            return "refused";
        case CommandOutcome::kSuperseded:
            return "superseded";
    }
    return "?";
}

AutopilotDriver::AutopilotDriver(hal::Uart& uart, const hal::Clock& clock, const LinkConfig& config)
    : uart_(uart),
      clock_(clock),
      config_(sanitized(config)),
      encoder_(config_.system_id, config_.component_id) {
    outcomes_.fill(CommandOutcome::kNone);
}

void AutopilotDriver::attach_signing(FrameSigner* signer, BasicSignatureVerifier* verifier) {
    encoder_.set_signer(signer);
    parser_.set_verifier(verifier);
}

void AutopilotDriver::service(Timestamp now) {
    now_ = now;
    std::uint8_t chunk[kReadChunk];
    std::size_t budget = kReadBudgetBytes;
    while (budget > 0) {
        const std::size_t want = budget < kReadChunk ? budget : kReadChunk;
        const hal::UartTransfer r = uart_.read(chunk, want);
        if (r.status == hal::UartStatus::kClosed || r.status == hal::UartStatus::kError) {
            ++counters_.uart_errors;
            break;
        }
        if (r.bytes == 0) break;
        counters_.bytes_read += r.bytes;
        budget -= r.bytes;
        parser_.parse(chunk, r.bytes, *this);
    }

    supervise_link();
    if (!heartbeat_sent_ || now - last_heartbeat_sent_ >= kHeartbeatPeriod) {
        Heartbeat hb;
        hb.type = mav::kTypeOnboardController;
        hb.autopilot = mav::kAutopilotInvalid;
        hb.system_status = mav::kStateActive;
        if (send(hb)) ++counters_.heartbeats_sent;
        last_heartbeat_sent_ = now;
        heartbeat_sent_ = true;
    }
    if (heartbeat_fresh_ &&
        (!timesync_sent_ || now - last_timesync_sent_ >= config_.timesync_interval)) {
        Timesync ts;
        ts.tc1 = 0;
        ts.ts1 = now.us() * 1000;
        ts.target_system = config_.target_system;
        ts.target_component = config_.target_component;
        if (send(ts)) {
            timesync_request_ns_ = ts.ts1;
            timesync_outstanding_ = true;
        }
        last_timesync_sent_ = now;
        timesync_sent_ = true;
    }
    service_offboard_request();
    service_commands();
    flush();
}

void AutopilotDriver::supervise_link() {
    heartbeat_fresh_ = have_heartbeat_ && now_ - last_heartbeat_ < config_.heartbeat_timeout;
    const bool state_fresh = have_state_ && now_ - last_state_ < config_.state_timeout;
    if (setpoint_streaming_ && now_ - last_setpoint_ >= config_.setpoint_timeout) {
        setpoint_streaming_ = false;
    }
    if (!heartbeat_fresh_ && have_heartbeat_ && !handshake_needed_) {
        // The autopilot went quiet: when it comes back (maybe rebooted) start over.
        handshake_needed_ = true;
        timesync_samples_ = 0;
        timesync_outstanding_ = false;
    }
    if (heartbeat_fresh_ && handshake_needed_) {
        handshake_needed_ = false;
        request_streams();
    } else if (heartbeat_fresh_ && !state_fresh &&
               (!streams_requested_ || now_ - last_stream_request_ >= config_.stream_rerequest)) {
        request_streams();
    }

    const bool connected = heartbeat_fresh_ && state_fresh;
    if (connected_ && !connected) {
        ++counters_.link_losses;
        status(mav::kSeverityWarning, "Kestrel: autopilot link lost (",
               heartbeat_fresh_ ? "no state)" : "no heartbeat)");
    } else if (!connected_ && connected) {
        if (ever_connected_) ++counters_.link_recoveries;
        status(mav::kSeverityInfo,
               ever_connected_ ? "Kestrel: autopilot link restored" : "Kestrel: autopilot link up");
        ever_connected_ = true;
    }
    connected_ = connected;
}

void AutopilotDriver::on_frame(const Frame& frame) {
    if (frame.sysid != config_.target_system || frame.compid != config_.target_component) {
        ++counters_.foreign_frames;
        return;
    }
    if (frame.is<Heartbeat>()) {
        on_heartbeat(frame.as<Heartbeat>());
    } else if (frame.is<Odometry>()) {
        on_odometry(frame.as<Odometry>());
    } else if (frame.is<LocalPositionNed>()) {
        on_local_position(frame.as<LocalPositionNed>());
    } else if (frame.is<AttitudeQuaternion>()) {
        on_attitude(frame.as<AttitudeQuaternion>());
    } else if (frame.is<Timesync>()) {
        on_timesync(frame.as<Timesync>());
    } else if (frame.is<SystemTime>()) {
        on_system_time(frame.as<SystemTime>());
    } else if (frame.is<CommandAck>()) {
        on_command_ack(frame.as<CommandAck>());
    }
}

void AutopilotDriver::on_heartbeat(const Heartbeat& m) {
    ++counters_.heartbeats_received;
    have_heartbeat_ = true;
    last_heartbeat_ = now_;
    heartbeat_fresh_ = true;
    const hal::FlightMode previous = mode_;
    custom_mode_ = m.custom_mode;
    armed_ = (m.base_mode & mav::kModeFlagSafetyArmed) != 0;
    if (!armed_) takeoff_sent_ = false;
    mode_ = flight_mode_from_custom_mode(config_.autopilot, m.custom_mode);
    if (previous == hal::FlightMode::kOffboard && mode_ != hal::FlightMode::kOffboard &&
        requested_mode_ == hal::FlightMode::kOffboard) {
        // Nobody here asked for this: the pilot's switch or an autopilot failsafe.
        ++counters_.overrides;
        requested_mode_ = hal::FlightMode::kUnknown;
        status(mav::kSeverityWarning, "Kestrel: override, left ",
               config_.autopilot == AutopilotType::kPx4 ? "offboard" : "guided");
    } else if (previous != hal::FlightMode::kOffboard && mode_ == hal::FlightMode::kOffboard &&
               requested_mode_ == hal::FlightMode::kOffboard) {
        status(mav::kSeverityInfo,
               "Kestrel: ", config_.autopilot == AutopilotType::kPx4 ? "offboard" : "guided",
               " confirmed");
    }
    confirm_from_heartbeat();
    if (config_.autopilot == AutopilotType::kArduPilot && mode_ == hal::FlightMode::kOffboard &&
        armed_ && !takeoff_sent_ && config_.guided_takeoff_m > 0.0 &&
        requested_mode_ == hal::FlightMode::kOffboard) {
        // ArduCopter flies no setpoints after arming until it has taken off.
        takeoff_sent_ = true;
        (void)command(hal::AutopilotCommand::kTakeoff, config_.guided_takeoff_m);
    }
}

void AutopilotDriver::note_autopilot_time(std::int64_t boot_us) {
    if (have_autopilot_time_ && boot_us + kRebootJumpUs < last_autopilot_us_) {
        on_autopilot_reboot();
    }
    have_autopilot_time_ = true;
    last_autopilot_us_ = boot_us;
}

void AutopilotDriver::on_autopilot_reboot() {
    ++counters_.reboots_detected;
    timesync_samples_ = 0;
    timesync_outstanding_ = false;
    timesync_sent_ = false;  // ask again at once
    have_reset_counter_ = false;
    have_attitude_ = false;
    takeoff_sent_ = false;
    offboard_wanted_ = false;
    requested_mode_ = hal::FlightMode::kUnknown;
    status(mav::kSeverityWarning, "Kestrel: autopilot rebooted, re-handshake");
    request_streams();
}

Timestamp AutopilotDriver::to_local(std::int64_t autopilot_us) const {
    if (!timesync_valid()) return now_;
    return Timestamp::from_us(autopilot_us - offset_ns_ / 1000);
}

void AutopilotDriver::publish(const hal::VehicleState& s) {
    hal::VehicleState out = s;
    if (out.stamp > now_ || out.stamp < now_ - kMaxStateAge) {
        ++counters_.stamps_clamped;
        out.stamp = now_;
    }
    if (have_state_ && out.stamp < state_.stamp) {
        ++counters_.states_rejected;  // older than what we already published
        return;
    }
    out.reset_counter = reset_counter_;
    state_ = out;
    have_state_ = true;
    state_fresh_flag_ = true;
    last_state_ = now_;
    ++counters_.states_published;
}

void AutopilotDriver::on_odometry(const Odometry& m) {
    const OdometryVelocityFrame velocity_frame = odometry_velocity_frame(m.child_frame_id);
    if (!is_local_ned_frame(m.frame_id) || velocity_frame == OdometryVelocityFrame::kUnsupported ||
        !finite(m.x, m.y, m.z) || !finite(m.vx, m.vy, m.vz) ||
        !finite(m.rollspeed, m.pitchspeed, m.yawspeed) || !is_valid_wire_quaternion(m.q) ||
        m.time_usec > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) {
        ++counters_.states_rejected;
        return;
    }
    const auto boot_us = static_cast<std::int64_t>(m.time_usec);
    note_autopilot_time(boot_us);
    if (have_reset_counter_ && m.reset_counter != reset_counter_) ++counters_.estimator_resets;
    have_reset_counter_ = true;
    reset_counter_ = m.reset_counter;

    hal::VehicleState s;
    s.stamp = to_local(boot_us);
    s.position = ned_to_enu(Eigen::Vector3d(m.x, m.y, m.z));
    s.orientation = ned_frd_to_enu_flu(from_wire_quaternion(m.q).normalized());
    const Eigen::Vector3d v(m.vx, m.vy, m.vz);
    s.velocity = velocity_frame == OdometryVelocityFrame::kBodyFrd
                     ? Eigen::Vector3d(s.orientation * frd_to_flu(v))
                     : ned_to_enu(v);
    s.angular_rate = frd_to_flu(Eigen::Vector3d(m.rollspeed, m.pitchspeed, m.yawspeed));
    publish(s);
}

void AutopilotDriver::on_attitude(const AttitudeQuaternion& m) {
    const std::array<float, 4> q{m.q1, m.q2, m.q3, m.q4};
    if (!is_valid_wire_quaternion(q) || !finite(m.rollspeed, m.pitchspeed, m.yawspeed)) {
        ++counters_.states_rejected;
        return;
    }
    note_autopilot_time(std::int64_t{m.time_boot_ms} * 1000);
    attitude_ = m;
    have_attitude_ = true;
    attitude_received_ = now_;
}

void AutopilotDriver::on_local_position(const LocalPositionNed& m) {
    if (!finite(m.x, m.y, m.z) || !finite(m.vx, m.vy, m.vz)) {
        ++counters_.states_rejected;
        return;
    }
    const std::int64_t boot_us = std::int64_t{m.time_boot_ms} * 1000;
    note_autopilot_time(boot_us);
    // The attitude must be recent enough to belong to this position.
    if (!have_attitude_ || now_ - attitude_received_ >= config_.state_timeout) return;
    hal::VehicleState s;
    s.stamp = to_local(boot_us);
    s.position = ned_to_enu(Eigen::Vector3d(m.x, m.y, m.z));
    s.velocity = ned_to_enu(Eigen::Vector3d(m.vx, m.vy, m.vz));
    const std::array<float, 4> q{attitude_.q1, attitude_.q2, attitude_.q3, attitude_.q4};
    s.orientation = ned_frd_to_enu_flu(from_wire_quaternion(q).normalized());
    s.angular_rate =
        frd_to_flu(Eigen::Vector3d(attitude_.rollspeed, attitude_.pitchspeed, attitude_.yawspeed));
    publish(s);
}

void AutopilotDriver::on_timesync(const Timesync& m) {
    const std::int64_t now_ns = now_.us() * 1000;
    if (m.tc1 == 0) {
        // The autopilot asks: answer with our time and its own echoed.
        Timesync reply;
        reply.tc1 = now_ns;
        reply.ts1 = m.ts1;
        reply.target_system = config_.target_system;
        reply.target_component = config_.target_component;
        (void)send(reply);
        return;
    }
    if (!timesync_outstanding_ || m.ts1 != timesync_request_ns_) {
        ++counters_.timesync_rejected;
        return;
    }
    timesync_outstanding_ = false;
    const std::int64_t rtt_ns = now_ns - m.ts1;
    if (rtt_ns < 0 || rtt_ns > config_.timesync_max_rtt.us() * 1000) {
        ++counters_.timesync_rejected;
        return;
    }
    // The autopilot read its clock about halfway through the round trip.
    const std::int64_t sample = m.tc1 - (m.ts1 + rtt_ns / 2);
    ++counters_.timesync_samples;
    if (timesync_samples_ > 0 && magnitude(sample - offset_ns_) > kRebootJumpUs * 1000) {
        on_autopilot_reboot();
    }
    // Running mean while converging, then a slow exponential filter against jitter.
    const std::int64_t weight = timesync_samples_ < 8 ? std::int64_t{timesync_samples_} + 1 : 8;
    offset_ns_ = timesync_samples_ == 0 ? sample : offset_ns_ + (sample - offset_ns_) / weight;
    if (timesync_samples_ < 1000000) ++timesync_samples_;
}

void AutopilotDriver::on_system_time(const SystemTime& m) {
    note_autopilot_time(std::int64_t{m.time_boot_ms} * 1000);
}

bool AutopilotDriver::poll_state(hal::VehicleState& out) {
    if (!state_fresh_flag_) return false;
    state_fresh_flag_ = false;
    out = state_;
    out.mode = mode_;
    out.armed = armed_;
    return true;
}

hal::LinkHealth AutopilotDriver::health() const {
    hal::LinkHealth h;
    h.connected = connected_;
    h.last_heartbeat = last_heartbeat_;
    h.last_state = last_state_;
    const ParserCounters& p = parser_.counters();
    h.frames_received = p.frames_ok;
    h.frames_dropped = p.crc_errors + p.signature_rejected + p.bad_incompat_flags + p.sequence_lost;
    return h;
}

}  // namespace kestrel::link
