// hal::AutopilotLink over MAVLink 2 on a hal::Uart: Kestrel as an onboard controller (type 18,
// component 191) of a PX4 or ArduCopter flight controller. Non-blocking; service(now) runs at
// the link task rate and does all periodic work (read and parse, heartbeat, stream requests,
// TIMESYNC, command retries, link supervision). Everything the rest of Kestrel sees is ENU/FLU
// on Kestrel's clock; NED/FRD and autopilot time exist only between here and the wire.
//
// Handshake: at start and whenever the autopilot comes back (heartbeat after a loss, or a
// detected reboot: its boot clock jumped back) the driver requests its state streams
// (PX4: ODOMETRY; ArduPilot: LOCAL_POSITION_NED + ATTITUDE_QUATERNION) with
// SET_MESSAGE_INTERVAL, and re-requests them while heartbeats arrive without state.
// Offboard / GUIDED is requested only after setpoints have streamed for offboard_prestream
// (refused at once with kNotReady if none are flowing) and counts as reached only when a
// HEARTBEAT shows the mode. Every COMMAND_LONG is resent at most command_retries times.
// All methods belong to one thread (the scheduler's); nothing allocates.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "base/ring_buffer.hpp"
#include "base/status.hpp"
#include "base/time.hpp"
#include "hal/autopilot_link.hpp"
#include "hal/clock.hpp"
#include "hal/uart.hpp"
#include "link/autopilot_driver_modes.hpp"
#include "link/link_config.hpp"
#include "link/mavlink_frame.hpp"
#include "link/mavlink_messages.hpp"
#include "link/mavlink_parser.hpp"

namespace kestrel::link {

enum class CommandOutcome : std::uint8_t {
    kNone,        // never requested
    kPending,     // queued, sent or waiting for the HEARTBEAT to confirm
    kAccepted,    // acknowledged (and, for mode / arming changes, seen in a HEARTBEAT)
    kRejected,    // COMMAND_ACK with a refusing result
    kTimedOut,    // no answer / no confirmation after every retry
    kRefused,     // refused here: no setpoint stream for offboard, not armed for take-off
    kSuperseded,  // a later command of the same group (mode, arming) replaced it
};
const char* to_string(CommandOutcome outcome);

struct DriverCounters {
    std::uint64_t bytes_read = 0;
    std::uint64_t uart_errors = 0;     // read/write reported kClosed or kError
    std::uint64_t tx_overflows = 0;    // frames not sent: the transmit buffer was full
    std::uint64_t foreign_frames = 0;  // valid frames from other systems / components
    std::uint64_t heartbeats_sent = 0;
    std::uint64_t heartbeats_received = 0;
    std::uint64_t states_published = 0;
    std::uint64_t states_rejected = 0;  // NaN, bad quaternion, unsupported frame ids
    std::uint64_t stamps_clamped = 0;   // mapped autopilot time implausible: receive time used
    std::uint64_t setpoints_sent = 0;
    std::uint64_t setpoints_rejected = 0;
    std::uint64_t commands_sent = 0;  // COMMAND_LONG frames, retries included
    std::uint64_t command_retries = 0;
    std::uint64_t commands_failed = 0;  // rejected or timed out
    std::uint64_t acks_unmatched = 0;
    std::uint64_t stream_requests = 0;  // handshakes (each asks for every state stream)
    std::uint64_t timesync_samples = 0;
    std::uint64_t timesync_rejected = 0;  // round trip too long or not our request
    std::uint64_t status_texts_sent = 0;
    std::uint64_t link_losses = 0;
    std::uint64_t link_recoveries = 0;
    std::uint64_t reboots_detected = 0;
    std::uint64_t estimator_resets = 0;  // ODOMETRY reset_counter changes
    std::uint64_t overrides = 0;         // left offboard / guided without Kestrel asking
};

class AutopilotDriver final : public hal::AutopilotLink, private FrameSink {
  public:
    static constexpr std::size_t kTxBufferBytes = 2048;    // ~22 ms of 921600 baud
    static constexpr std::size_t kReadBudgetBytes = 4096;  // per service(): the work budget
    static constexpr std::size_t kMaxPendingCommands = 8;
    static constexpr std::size_t kMaxSenders = 8;
    static constexpr std::size_t kCommandKinds = 7;  // hal::AutopilotCommand + stream request

    // `config` should have passed validate(); ids of 0 are replaced by the defaults.
    AutopilotDriver(hal::Uart& uart, const hal::Clock& clock, const LinkConfig& config);

    // Signs outgoing frames / verifies incoming ones (nullptr: off). Both must outlive the driver.
    void attach_signing(FrameSigner* signer, BasicSignatureVerifier* verifier);

    void service(Timestamp now);

    bool poll_state(hal::VehicleState& out) override;
    // kNotFinite for NaN / Inf, kCapacityExceeded when the transmit buffer is full,
    // kNotReady when the link is down (the frame is still written), else kOk.
    Status send_setpoint(const hal::Setpoint& setpoint) override;
    // kOk when queued (follow it with outcome()); kNotReady when the link is down or a
    // precondition fails (no setpoint stream for kEnterOffboard, not armed for kTakeoff);
    // kInvalidArgument for a bad take-off height; kCapacityExceeded when the queue is full.
    // Take-off height: `value` metres (0: guided_takeoff_m). PX4 flies its own MIS_TAKEOFF_ALT.
    Status command(hal::AutopilotCommand command, double value = 0.0) override;
    hal::LinkHealth health() const override;

    // STATUSTEXT to the ground station (through the autopilot); at most 50 characters are sent.
    Status send_status_text(std::uint8_t severity, const char* text);

    hal::FlightMode mode() const { return mode_; }
    bool armed() const { return armed_; }
    std::uint32_t custom_mode() const { return custom_mode_; }
    CommandOutcome outcome(hal::AutopilotCommand command) const;
    bool timesync_valid() const { return timesync_samples_ > 0; }
    // Autopilot boot clock minus Kestrel's clock (valid once timesync_valid()).
    Duration autopilot_clock_offset() const { return Duration::from_us(offset_ns_ / 1000); }
    const DriverCounters& counters() const { return counters_; }
    const ParserCounters& parser_counters() const { return parser_.counters(); }
    const LinkConfig& config() const { return config_; }

  private:
    enum class Expect : std::uint8_t { kAck, kCustomMode, kArmed, kDisarmed };
    struct PendingCommand {
        CommandLong message;
        std::uint8_t kind = 0;  // hal::AutopilotCommand, or kStreamRequestKind
        Expect expect = Expect::kAck;
        std::uint32_t expected_custom_mode = 0;
        int attempts = 0;
        bool acked = false;
        Timestamp last_sent;
    };
    static constexpr std::uint8_t kStreamRequestKind = 6;

    void on_frame(const Frame& frame) override;
    void on_heartbeat(const Heartbeat& m);
    void on_odometry(const Odometry& m);
    void on_local_position(const LocalPositionNed& m);
    void on_attitude(const AttitudeQuaternion& m);
    void on_timesync(const Timesync& m);
    void on_system_time(const SystemTime& m);
    void on_command_ack(const CommandAck& m);
    void note_autopilot_time(std::int64_t boot_us);
    void on_autopilot_reboot();
    Timestamp to_local(std::int64_t autopilot_us) const;
    void publish(const hal::VehicleState& s);

    void supervise_link();
    void request_streams();
    void service_offboard_request();
    void service_commands();
    void confirm_from_heartbeat();
    void finish_front(CommandOutcome outcome);
    Status queue_command(std::uint8_t kind, std::uint16_t id, std::array<float, 7> params,
                         Expect expect, std::uint32_t expected_custom_mode = 0);
    Status queue_mode(hal::AutopilotCommand kind, hal::FlightMode mode);
    void drop_group(std::uint8_t kind);
    void send_command(PendingCommand& pending);
    bool stream_flowing(Timestamp now) const;
    void status(std::uint8_t severity, const char* a, const char* b = "", const char* c = "");

    template <typename Message>
    bool send(const Message& message);
    void flush();

    hal::Uart& uart_;
    const hal::Clock& clock_;
    LinkConfig config_;
    FrameEncoder encoder_;
    FrameParser<kMaxSenders> parser_;
    RingBuffer<std::uint8_t, kTxBufferBytes> tx_;
    Timestamp now_;  // of the current service() (used by the frame callbacks)

    // Autopilot as last heard.
    bool have_heartbeat_ = false;
    Timestamp last_heartbeat_;
    std::uint32_t custom_mode_ = 0;
    hal::FlightMode mode_ = hal::FlightMode::kUnknown;
    bool armed_ = false;
    bool connected_ = false;
    bool ever_connected_ = false;
    bool heartbeat_fresh_ = false;
    bool handshake_needed_ = true;
    Timestamp last_stream_request_;
    bool streams_requested_ = false;
    Timestamp last_heartbeat_sent_;
    bool heartbeat_sent_ = false;

    // State.
    hal::VehicleState state_;
    bool have_state_ = false;
    bool state_fresh_flag_ = false;  // a state arrived since the last poll_state()
    Timestamp last_state_;
    bool have_reset_counter_ = false;
    std::uint8_t reset_counter_ = 0;
    bool have_autopilot_time_ = false;
    std::int64_t last_autopilot_us_ = 0;
    AttitudeQuaternion attitude_;  // ArduPilot: joined with LOCAL_POSITION_NED
    bool have_attitude_ = false;
    Timestamp attitude_received_;

    // TIMESYNC: offset_ns_ = autopilot boot time - local time.
    std::int64_t offset_ns_ = 0;
    std::uint32_t timesync_samples_ = 0;
    std::int64_t timesync_request_ns_ = 0;
    bool timesync_outstanding_ = false;
    Timestamp last_timesync_sent_;
    bool timesync_sent_ = false;

    // Setpoint stream and modes.
    bool setpoint_streaming_ = false;
    Timestamp stream_started_;
    Timestamp last_setpoint_;
    bool offboard_wanted_ = false;  // kEnterOffboard accepted, waiting for the prestream
    hal::FlightMode requested_mode_ = hal::FlightMode::kUnknown;
    bool takeoff_sent_ = false;  // ArduPilot automatic NAV_TAKEOFF, once per arming

    std::array<PendingCommand, kMaxPendingCommands> pending_{};
    std::size_t pending_count_ = 0;
    std::array<CommandOutcome, kCommandKinds> outcomes_{};
    DriverCounters counters_;
};

template <typename Message>
inline bool AutopilotDriver::send(const Message& message) {
    // Check the room first: the encoder advances the sequence for every frame it writes.
    if (tx_.capacity() - tx_.size() < kMaxFrameLength) {
        ++counters_.tx_overflows;
        return false;
    }
    std::uint8_t frame[kMaxFrameLength];
    const Result<std::size_t> n = encoder_.encode(message, frame, sizeof frame);
    if (!n.ok()) return false;
    for (std::size_t i = 0; i < n.value(); ++i) (void)tx_.push(frame[i]);
    return true;
}

}  // namespace kestrel::link
