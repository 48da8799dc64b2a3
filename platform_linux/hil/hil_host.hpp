// The HIL host's mission: the simulator (world, target, SimAutopilot, cameras, depth camera) as
// a PX4 flight controller on a pseudo-terminal (MavlinkVehicle) plus the HIL socket for the
// lockstep clock and the simulated sensors. One step (5 ms, the flight side's tick):
//   1. advance the physics and sensors to t; send the heartbeat / ODOMETRY due (pty)
//   2. send the detections and depth frame released at t, then TIME_STEP(t, pty bytes written)
//   3. wait for ACK(t, flight bytes written), read exactly those bytes from the pty and handle
//      them (setpoints, commands) at t
// so every run of a scenario gives the same bytes both ways. The target starts moving when the
// vehicle first reaches the take-off height in offboard (the tracker's take-off is done).
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "params/params.hpp"
#include "platform_linux/hil/hil_protocol.hpp"
#include "platform_linux/hil/mavlink_vehicle.hpp"
#include "platform_linux/sim/fault_uart.hpp"
#include "platform_linux/sim/scenario.hpp"

namespace kestrel::hil {

struct HostOptions {
    sim::Scenario scenario;
    Params params;                   // the board's defaults (depth pixel skip, limits)
    std::string link_path;           // symlink to the pty ("" : only print the pty path)
    std::string socket_path;         // required
    std::string flight_params_path;  // write the scenario's overrides for kestrel_flight here
    double connect_timeout_s = 60.0;
    double step_timeout_s = 30.0;     // wall clock per step (qemu is slow, not that slow)
    double takeoff_timeout_s = 30.0;  // simulated
    bool realtime = false;            // pace the steps on the wall clock and count the late ones
    bool send_depth = true;
    bool quiet = false;
};

struct HostResult {
    bool completed = false;  // the mission ran its duration
    std::string error;       // why not
    bool takeoff_completed = false;
    double duration_s = 0.0;  // mission time (after take-off)
    double tracking_rate = 0.0;
    int collisions = 0;
    double min_clearance_m = 0.0;
    double visible_share = 0.0;
    std::uint64_t steps = 0;
    std::uint64_t late_steps = 0;  // realtime: ACK after the step's wall deadline
    double wall_s = 0.0;
    std::uint64_t detections_sent = 0;
    std::uint64_t depth_frames_sent = 0;
    std::uint64_t pty_bytes_in = 0, pty_bytes_out = 0;
    std::uint64_t socket_bytes_in = 0, socket_bytes_out = 0;
    std::uint64_t socket_crc_errors = 0;
    link::ParserCounters parser;  // MAVLink received by the host
    MavlinkVehicleStats vehicle;
    sim::UartFaultCounters uart_faults;  // uart_corruption faults applied on the pty
    std::optional<Stats> flight;         // the flight side's own link figures (STATS)
    std::string pty_path;
};

// Runs the whole mission; progress and errors go to stderr / stdout.
HostResult run_host(const HostOptions& options);
std::string host_summary_json(const HostResult& r, const sim::Scenario& scenario);
void print_host_summary(const HostResult& r);

}  // namespace kestrel::hil
