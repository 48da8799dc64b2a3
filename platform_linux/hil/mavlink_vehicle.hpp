// The simulated vehicle as a PX4 flight controller on a serial line: MAVLink 2 around a
// sim::SimAutopilot (which owns the vehicle physics and the flight-mode logic), over any
// hal::Uart (the HIL host's pty, or a fake UART in tests). Towards its companion it behaves as
// PX4 does:
//   - HEARTBEAT at 1 Hz (custom_mode: PX4 main/sub modes of the SimAutopilot's mode, armed flag)
//   - ODOMETRY (frame LOCAL_NED, velocity in BODY_FRD) only at the interval requested by
//     SET_MESSAGE_INTERVAL(331); TIMESYNC requests answered with its boot time
//   - COMMAND_LONG: ARM_DISARM, DO_SET_MODE (offboard: accepted only while setpoints stream,
//     DENIED otherwise; hold; land), NAV_TAKEOFF (param7 NaN: mis_takeoff_alt_m), NAV_LAND,
//     SET_MESSAGE_INTERVAL; each answered with a COMMAND_ACK; anything else UNSUPPORTED
//   - SET_POSITION_TARGET_LOCAL_NED: the setpoint stream; when it stops the SimAutopilot drops
//     out of offboard into hold (PX4's offboard-loss failsafe)
// Its boot clock is the simulation time. The caller drives it in lockstep: receive(now) after
// the flight side has run a step, transmit(now) before the next.
#pragma once

#include <cstdint>

#include "hal/uart.hpp"
#include "link/mavlink_frame.hpp"
#include "link/mavlink_messages.hpp"
#include "link/mavlink_parser.hpp"
#include "platform_linux/sim/sim_autopilot.hpp"

namespace kestrel::hil {

struct MavlinkVehicleConfig {
    std::uint8_t system_id = 1;
    std::uint8_t component_id = 1;
    Duration heartbeat_period = Duration::from_ms(1000);
    double mis_takeoff_alt_m = 2.5;  // PX4 MIS_TAKEOFF_ALT
};

struct MavlinkVehicleStats {
    std::uint64_t bytes_received = 0;
    std::uint64_t frames_sent = 0;
    std::uint64_t heartbeats_received = 0;  // from the companion
    std::uint64_t setpoints_received = 0;
    std::uint64_t setpoints_rejected = 0;  // non-finite, or not in LOCAL_NED
    std::uint64_t commands_received = 0;
    std::uint64_t commands_denied = 0;
    std::uint64_t commands_unsupported = 0;
    std::uint64_t stream_requests = 0;  // SET_MESSAGE_INTERVAL
    std::uint64_t timesync_answers = 0;
    std::uint64_t odometry_sent = 0;
    std::uint64_t tx_dropped = 0;  // frames the UART did not take
    std::uint64_t offboard_requests = 0;
    std::uint64_t offboard_denied = 0;  // requested before the setpoint stream flowed
    std::uint64_t offboard_entries = 0;
    std::uint64_t offboard_dropouts = 0;  // left offboard for hold with no command asking
    // The handshake, as PX4 would have seen it: heartbeats and a stream request from the
    // companion, setpoints streaming before the accepted offboard request.
    bool offboard_via_handshake = false;
    std::uint64_t setpoints_before_offboard = 0;
};

class MavlinkVehicle final : private link::FrameSink {
  public:
    // Both must outlive the vehicle.
    MavlinkVehicle(sim::SimAutopilot& autopilot, hal::Uart& uart,
                   const MavlinkVehicleConfig& config = {});

    // Reads and handles everything waiting on the UART, at simulation time `now`.
    void receive(Timestamp now);
    // Sends what is due at `now` (heartbeat, odometry).
    void transmit(Timestamp now);

    const MavlinkVehicleStats& stats() const { return stats_; }
    const link::ParserCounters& parser_counters() const { return parser_.counters(); }
    std::int64_t odometry_interval_us() const { return odometry_interval_us_; }

  private:
    void on_frame(const link::Frame& frame) override;
    void on_command(const link::CommandLong& c);
    void on_setpoint(const link::SetPositionTargetLocalNed& m);
    std::uint8_t set_mode(const link::CommandLong& c);
    std::uint8_t result_of(Status status);
    void ack(std::uint16_t command, std::uint8_t result);
    void send_heartbeat();
    void send_odometry();
    void track_mode();
    template <typename Message>
    void send(const Message& m);

    sim::SimAutopilot& autopilot_;
    hal::Uart& uart_;
    MavlinkVehicleConfig config_;
    link::FrameEncoder encoder_;
    link::FrameParser<4> parser_;
    Timestamp now_;
    bool heartbeat_started_ = false;
    Timestamp next_heartbeat_;
    std::int64_t odometry_interval_us_ = 0;  // 0: not streaming
    Timestamp next_odometry_;
    bool hold_commanded_ = false;  // the last mode change away from offboard was asked for
    hal::FlightMode last_mode_ = hal::FlightMode::kUnknown;
    MavlinkVehicleStats stats_;
};

}  // namespace kestrel::hil
