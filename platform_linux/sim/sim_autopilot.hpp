// hal::AutopilotLink implemented by a simulated flight controller that behaves like PX4 towards
// its companion computer: disarmed on the ground at start; kArm, kTakeoff (climb to the height
// and hold), kEnterOffboard only while setpoints stream, offboard loss -> hold, kHold, kLand
// (descend, disarm on the ground). Lockstep: the caller gives the time; step(now) advances the
// physics to now. States come out at the state rate, stamped with the simulation time.
//
// Command results: kOk accepted; kInfeasible refused in this state (PX4's DENIED ack);
// kInvalidArgument bad value; kNotReady no answer (link lost). Setpoints are fire-and-forget:
// they return kOk even when the link drops them (kNotFinite for NaN / Inf).
//
// Reported mode: kHold during takeoff, landed idle and hold; kOffboard; kLand while landing and
// after the landing disarmed; kManual after the pilot override hook.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "hal/autopilot_link.hpp"
#include "platform_linux/sim/vehicle.hpp"

namespace kestrel::sim {

struct SimAutopilotConfig {
    VehicleParams vehicle;
    Duration state_period = Duration::from_ms(10);  // 100 Hz odometry
    Duration heartbeat_period = Duration::from_ms(1000);
    Duration heartbeat_timeout = Duration::from_ms(1500);  // connected while both are fresh
    Duration state_timeout = Duration::from_ms(500);
    // Offboard: accepted when setpoints have come at least every `offboard_max_gap` for the
    // last `offboard_min_stream`; left for hold when none came for `offboard_max_gap`.
    Duration offboard_max_gap = Duration::from_ms(500);
    Duration offboard_min_stream = Duration::from_ms(500);
    double takeoff_speed = 1.0;           // m/s (PX4 MPC_TKO_SPEED)
    double land_speed = 0.7;              // m/s (MPC_LAND_SPEED)
    double takeoff_done_tolerance = 0.1;  // m; then the mode becomes hold
};

class SimAutopilot final : public hal::AutopilotLink {
  public:
    SimAutopilot(const SimAutopilotConfig& config, const Eigen::Vector3d& start, double yaw,
                 Timestamp start_time);

    // Advances the physics (whole vehicle steps) and the autopilot's logic to `now`.
    void step(Timestamp now);

    bool poll_state(hal::VehicleState& out) override;
    Status send_setpoint(const hal::Setpoint& setpoint) override;
    Status command(hal::AutopilotCommand command, double value = 0.0) override;
    hal::LinkHealth health() const override;

    // Test hooks.
    // The estimator jumps: reported positions shift by `offset` (cumulative), reset_counter
    // changes, and setpoints are read in the shifted frame from then on, as PX4 would.
    void simulate_estimator_reset(const Eigen::Vector3d& offset);
    // A pilot takes over: mode kManual, the vehicle holds where it is (the pilot hovers).
    void simulate_pilot_override();
    // Nothing crosses the link for `duration` from the current time: no states, heartbeats,
    // setpoints or command answers.
    void simulate_link_loss(Duration duration);

    // Ground truth.
    const Vehicle& vehicle() const { return vehicle_; }
    hal::FlightMode mode() const;
    bool armed() const { return vehicle_.armed(); }
    Timestamp now() const { return now_; }
    const Eigen::Vector3d& estimator_offset() const { return offset_; }
    std::uint64_t setpoints_received() const { return setpoints_received_; }

  private:
    enum class Phase : std::uint8_t { kIdle, kTakeoff, kHold, kOffboard, kLand, kManual };

    bool link_up() const { return now_ >= link_lost_until_; }
    bool streaming() const;
    void hold_here();
    void apply_setpoint();
    void update_logic();
    void emit_frames();
    hal::VehicleState snapshot() const;

    SimAutopilotConfig config_;
    Vehicle vehicle_;
    Phase phase_ = Phase::kIdle;
    bool landed_by_land_ = false;  // mode kLand stays reported after an auto-disarm
    Timestamp now_;
    TrackingSetpoint hold_;
    double takeoff_height_ = 0.0;
    Timestamp land_contact_since_;
    // Setpoint stream.
    hal::Setpoint last_setpoint_;
    bool has_setpoint_ = false;
    Timestamp last_setpoint_time_;
    Timestamp stream_start_;
    std::uint64_t setpoints_received_ = 0;
    // Estimator.
    Eigen::Vector3d offset_ = Eigen::Vector3d::Zero();
    std::uint8_t reset_counter_ = 0;
    // Link.
    Timestamp link_lost_until_;
    Timestamp next_state_;
    Timestamp next_heartbeat_;
    hal::VehicleState pending_;
    bool has_pending_ = false;
    hal::LinkHealth health_;
};

}  // namespace kestrel::sim
