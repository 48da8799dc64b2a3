#include "platform_linux/hil/hil_host.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <thread>

#include "platform_linux/hil/hil_socket.hpp"
#include "platform_linux/hil/pseudo_terminal.hpp"
#include "platform_linux/sim/collision.hpp"
#include "platform_linux/sim/fault_uart.hpp"
#include "platform_linux/sim/mission.hpp"
#include "platform_linux/sim/sim_autopilot.hpp"
#include "platform_linux/sim/sim_depth_camera.hpp"
#include "platform_linux/sim/sim_target_cameras.hpp"

namespace kestrel::hil {

namespace {

constexpr Duration kStep = Duration::from_ms(5);  // the flight side's 200 Hz tick
constexpr double kTrackingThreshold = 3.0;        // m, the paper's r_t
constexpr double kArriveTolerance = 0.3;          // m: take-off done (the tracker's test)

// The scenario's decisions (sim::mission_params) as a kestrel_flight parameter file: every
// parameter whose value differs from the board's.
bool write_flight_params(const sim::Scenario& s, const sim::World& world, const Params& board,
                         const std::string& path, std::string& error) {
    std::ofstream out(path);
    if (!out) {
        error = "cannot write " + path;
        return false;
    }
    out.precision(17);
    const Params mission = sim::mission_params(s, world, board);
    out << "# Written by kestrel_hil_host for scenario `" << s.name << "`\n";
    for (std::size_t i = 0; i < param_count(); ++i) {
        const double value = param_value(mission, i);
        if (value != param_value(board, i)) out << param_spec(i).name << " " << value << "\n";
    }
    return static_cast<bool>(out);
}

double seconds_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

HostResult run_host(const HostOptions& o) {
    HostResult r;
    const auto wall_start = std::chrono::steady_clock::now();
    const sim::Scenario& scenario = o.scenario;
    sim::ScenarioSetup setup = sim::build_scenario(scenario);
    const sim::World& world = setup.world;
    const sim::TargetPath& target = *setup.target;
    if (!o.flight_params_path.empty() &&
        !write_flight_params(scenario, world, o.params, o.flight_params_path, r.error)) {
        return r;
    }

    // The simulator, as in sim::run_mission.
    const Eigen::Vector3d ground_start(scenario.uav.start.x(), scenario.uav.start.y(),
                                       world.config().bounds_min.z());
    const Eigen::Vector3d to_target = target.position(0.0) - scenario.uav.start;
    sim::SimAutopilotConfig autopilot_config;
    autopilot_config.vehicle.ground_z = world.config().bounds_min.z();
    sim::SimAutopilot autopilot(autopilot_config, ground_start,
                                std::atan2(to_target.y(), to_target.x()), Timestamp());
    sim::SimTargetCamerasConfig camera_config;
    camera_config.noise_sigma_m = scenario.sensing.detection_noise_m;
    camera_config.dropout = scenario.sensing.dropout;
    camera_config.seed = scenario.seed * 7919 + 17;
    sim::SimTargetCameras cameras(world, camera_config);
    sim::SimDepthCameraConfig depth_config;
    depth_config.pixel_skip = o.params.map_pixel_skip;
    sim::SimDepthCamera depth(world, depth_config);
    sim::CollisionChecker collision(world);

    PseudoTerminal pty;
    if (!pty.open(r.error)) return r;
    r.pty_path = pty.slave_path();
    if (!o.link_path.empty() && !pty.make_link(o.link_path, r.error)) return r;
    // uart_corruption faults act on the pty both ways; the other faults are the simulator's.
    sim::FaultyUart uart(pty, scenario.seed * 0x9E3779B97F4A7C15ULL + 0x0A127);
    for (std::size_t i = 0; i < scenario.faults.size(); ++i) {
        if (scenario.faults[i].type == sim::FaultType::kUartCorruption) continue;
        std::cerr << "warning: faults[" << i << "] (" << to_string(scenario.faults[i].type)
                  << "): ignored by kestrel_hil_host (only uart_corruption is applied in HIL)\n";
    }
    MavlinkVehicle vehicle(autopilot, uart);
    std::cout << "kestrel_hil_host: autopilot (PX4, MAVLink 2) on " << pty.slave_path()
              << (o.link_path.empty() ? "" : " (link " + o.link_path + ")") << "\n";

    const int listen_fd = listen_at(o.socket_path, r.error);
    if (listen_fd < 0) return r;
    std::cout << "kestrel_hil_host: waiting for kestrel_flight on " << o.socket_path << std::endl;
    const int fd = accept_within(listen_fd, o.connect_timeout_s, r.error);
    ::close(listen_fd);
    ::unlink(o.socket_path.c_str());
    if (fd < 0) return r;
    Channel channel(fd);

    std::vector<std::uint8_t> out;
    Hello hello;
    hello.step_us = static_cast<std::uint32_t>(kStep.us());
    if (o.send_depth) {
        hello.depth_width = static_cast<std::uint16_t>(depth_config.width);
        hello.depth_height = static_cast<std::uint16_t>(depth_config.height);
    }
    for (int c = 0; c < sim::SimTargetCamerasConfig::kCameras; ++c)
        hello.camera_to_body.push_back(cameras.extrinsic(static_cast<std::uint8_t>(c)).value());
    append_hello(hello, out);
    if (!channel.send(out)) {
        r.error = "the flight side closed the socket before HELLO";
        return r;
    }

    bool started = false;
    Timestamp mission_start;
    double tracked = 0.0, visible = 0.0, flown = 0.0, min_clearance = 1e9;
    bool in_contact = false;
    double next_progress = 0.0;
    const double dt = kStep.seconds();
    StaticVector<hal::TargetDetection, 32> detections;
    RawMessage raw;
    Timestamp now;
    const auto paced_start = std::chrono::steady_clock::now();
    while (true) {
        now = now + kStep;
        if (!started && now.seconds() > o.takeoff_timeout_s) {
            r.error = "no take-off within " + std::to_string(o.takeoff_timeout_s) + " s";
            break;
        }
        const double t = started ? (now - mission_start).seconds() : 0.0;
        if (started && t > scenario.duration_s) {
            r.completed = true;
            break;
        }
        // 1. physics and sensors to `now`; MAVLink due.
        double error_rate = 0.0, loss_rate = 0.0;
        for (const sim::FaultSpec& f : scenario.faults) {
            if (f.type != sim::FaultType::kUartCorruption || !started || !f.active(t)) continue;
            error_rate = std::max(error_rate, f.byte_error_rate);
            loss_rate = std::max(loss_rate, f.byte_loss_rate);
        }
        uart.set_rates(error_rate, loss_rate);
        autopilot.step(now);
        const sim::Vehicle& v = autopilot.vehicle();
        const map::BodyPose pose{v.position(), v.orientation()};
        const Eigen::Vector3d target_p = target.position(t);
        cameras.update(now, pose, target_p);
        depth.update(now, pose, target_p);
        vehicle.transmit(now);
        // 2. sensors and the step over the socket.
        out.clear();
        detections.clear();
        cameras.poll(detections);
        for (const hal::TargetDetection& d : detections) append_detection(d, out);
        r.detections_sent += detections.size();
        map::DepthFrame frame;
        if (depth.poll(frame) && o.send_depth) {
            DepthFrameMessage m;
            m.stamp = frame.stamp;
            m.width = static_cast<std::uint16_t>(frame.width);
            m.height = static_cast<std::uint16_t>(frame.height);
            m.skip = static_cast<std::uint8_t>(std::max(1, o.params.map_pixel_skip));
            m.intrinsics = frame.intrinsics;
            m.camera_to_body = depth.extrinsic();
            append_depth_frame(m, frame.depth_mm, out);
            ++r.depth_frames_sent;
        }
        append_time_step(TimeStep{now, pty.bytes_written()}, out);
        if (!channel.send(out)) {
            r.error = "the flight side closed the socket";
            break;
        }
        // 3. the flight side's answer.
        Ack ack;
        Receive got = Receive::kInterrupted;
        while (got == Receive::kInterrupted) got = channel.receive(raw, o.step_timeout_s);
        if (got != Receive::kMessage || !decode(raw, ack) || ack.t != now) {
            r.error = std::string("no ACK for t = ") + std::to_string(now.seconds()) + " s (" +
                      (got == Receive::kMessage ? "unexpected message" : to_string(got)) + ")";
            break;
        }
        if (!pty.wait_received(ack.link_bytes, o.step_timeout_s)) {
            r.error = "the flight side's MAVLink bytes did not arrive on the pty";
            break;
        }
        vehicle.receive(now);
        ++r.steps;
        if (o.realtime) {
            const double due = now.seconds();
            const double wall = seconds_since(paced_start);
            if (wall > due + dt) ++r.late_steps;
            if (wall < due) std::this_thread::sleep_for(std::chrono::duration<double>(due - wall));
        }

        // Mission bookkeeping, as sim::run_mission.
        if (!started && autopilot.mode() == hal::FlightMode::kOffboard &&
            (v.position() - scenario.uav.start).norm() < kArriveTolerance &&
            v.velocity().norm() < 0.3) {
            started = true;
            mission_start = now;
            r.takeoff_completed = true;
            if (!o.quiet) std::cout << "  t=" << now.seconds() << " s: airborne, target starts\n";
        }
        if (!started) continue;
        flown += dt;
        const double distance = (target_p - v.position()).head<2>().norm();
        if (distance < kTrackingThreshold) tracked += dt;
        bool seen = false;
        for (int c = 0; c < sim::SimTargetCamerasConfig::kCameras && !seen; ++c)
            seen = cameras.sees(c, pose, target_p);
        if (seen) visible += dt;
        min_clearance =
            std::min(min_clearance, collision.clearance(v.position()) - scenario.uav.radius);
        const bool contact = collision.sphere_collides(v.position(), scenario.uav.radius);
        if (contact && !in_contact) ++r.collisions;
        in_contact = contact;
        if (!o.quiet && t >= next_progress) {
            std::printf("  t=%5.1f s  distance %.2f m  %s\n", t, distance,
                        seen ? "seen" : "not seen");
            std::fflush(stdout);
            next_progress += 2.0;
        }
    }

    // Ask the flight side for its figures.
    out.clear();
    append_end(End{now}, out);
    if (channel.send(out)) {
        Stats stats;
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
        while (std::chrono::steady_clock::now() < deadline) {
            const Receive got = channel.receive(raw, 10.0);
            if (got == Receive::kInterrupted) continue;
            if (got != Receive::kMessage) break;
            if (decode(raw, stats)) {
                r.flight = stats;
                break;
            }
        }
    }
    vehicle.receive(now);
    r.duration_s = flown;
    r.tracking_rate = flown > 0 ? tracked / flown : 0.0;
    r.visible_share = flown > 0 ? visible / flown : 0.0;
    r.min_clearance_m = flown > 0 ? min_clearance : 0.0;
    r.pty_bytes_in = pty.bytes_read();
    r.pty_bytes_out = pty.bytes_written();
    r.socket_bytes_in = channel.bytes_received();
    r.socket_bytes_out = channel.bytes_sent();
    r.socket_crc_errors = channel.counters().crc_errors;
    r.parser = vehicle.parser_counters();
    r.vehicle = vehicle.stats();
    r.uart_faults = uart.counters();
    r.wall_s = seconds_since(wall_start);
    return r;
}

std::string host_summary_json(const HostResult& r, const sim::Scenario& scenario) {
    const MavlinkVehicleStats& v = r.vehicle;
    nlohmann::json j;
    j["scenario"] = scenario.name;
    j["seed"] = scenario.seed;
    j["completed"] = r.completed;
    j["error"] = r.error;
    j["takeoff_completed"] = r.takeoff_completed;
    j["duration_s"] = r.duration_s;
    j["tracking_rate"] = r.tracking_rate;
    j["collisions"] = r.collisions;
    j["min_clearance_m"] = r.min_clearance_m;
    j["visible_share"] = r.visible_share;
    j["steps"] = r.steps;
    j["late_steps"] = r.late_steps;
    j["offboard"] = {{"via_handshake", v.offboard_via_handshake},
                     {"requests", v.offboard_requests},
                     {"denied", v.offboard_denied},
                     {"entries", v.offboard_entries},
                     {"dropouts", v.offboard_dropouts},
                     {"setpoints_before", v.setpoints_before_offboard}};
    j["link"] = {{"frames_received", r.parser.frames_ok},
                 {"frames_sent", v.frames_sent},
                 {"crc_errors", r.parser.crc_errors},
                 {"sequence_lost", r.parser.sequence_lost},
                 {"bytes_skipped", r.parser.bytes_skipped},
                 {"bytes_in", r.pty_bytes_in},
                 {"bytes_out", r.pty_bytes_out},
                 {"heartbeats_received", v.heartbeats_received},
                 {"setpoints_received", v.setpoints_received},
                 {"commands_received", v.commands_received},
                 {"commands_denied", v.commands_denied},
                 {"stream_requests", v.stream_requests},
                 {"timesync_answers", v.timesync_answers},
                 {"odometry_sent", v.odometry_sent},
                 {"tx_dropped", v.tx_dropped}};
    j["socket"] = {{"bytes_in", r.socket_bytes_in},
                   {"bytes_out", r.socket_bytes_out},
                   {"crc_errors", r.socket_crc_errors},
                   {"detections_sent", r.detections_sent},
                   {"depth_frames_sent", r.depth_frames_sent}};
    if (r.flight) {
        const Stats& f = *r.flight;
        j["flight_link"] = {{"frames_received", f.frames_received},
                            {"crc_errors", f.crc_errors},
                            {"frames_dropped", f.frames_dropped},
                            {"bytes_read", f.bytes_read},
                            {"setpoints_sent", f.setpoints_sent},
                            {"tx_overflows", f.tx_overflows},
                            {"steps", f.steps}};
    } else {
        j["flight_link"] = nullptr;
    }
    const sim::UartFaultCounters& u = r.uart_faults;
    j["faults"] = {{"uart_bytes_corrupted_tx", u.bytes_corrupted_tx},
                   {"uart_bytes_lost_tx", u.bytes_lost_tx},
                   {"uart_bytes_corrupted_rx", u.bytes_corrupted_rx},
                   {"uart_bytes_lost_rx", u.bytes_lost_rx}};
    j["timing"] = {{"wall_s", r.wall_s}};
    return j.dump(2) + "\n";
}

void print_host_summary(const HostResult& r) {
    const MavlinkVehicleStats& v = r.vehicle;
    std::printf("HIL mission %s%s%s\n", r.completed ? "completed" : "FAILED",
                r.error.empty() ? "" : ": ", r.error.c_str());
    std::printf("  tracking rate   %.3f over %.1f s (target seen %.0f%%)\n", r.tracking_rate,
                r.duration_s, 100.0 * r.visible_share);
    std::printf("  collisions      %d (min clearance %.2f m)\n", r.collisions, r.min_clearance_m);
    std::printf(
        "  offboard        %s (requests %llu, denied %llu, entries %llu, drop-outs %llu)\n",
        v.offboard_via_handshake ? "entered via the handshake" : "NOT entered via handshake",
        static_cast<unsigned long long>(v.offboard_requests),
        static_cast<unsigned long long>(v.offboard_denied),
        static_cast<unsigned long long>(v.offboard_entries),
        static_cast<unsigned long long>(v.offboard_dropouts));
    std::printf("  link (host)     %llu frames in, %llu out, %llu CRC errors, %llu lost\n",
                static_cast<unsigned long long>(r.parser.frames_ok),
                static_cast<unsigned long long>(v.frames_sent),
                static_cast<unsigned long long>(r.parser.crc_errors),
                static_cast<unsigned long long>(r.parser.sequence_lost));
    if (r.flight) {
        std::printf("  link (flight)   %llu frames in, %llu CRC errors, %llu dropped\n",
                    static_cast<unsigned long long>(r.flight->frames_received),
                    static_cast<unsigned long long>(r.flight->crc_errors),
                    static_cast<unsigned long long>(r.flight->frames_dropped));
    }
    std::printf("  socket          %llu detections, %llu depth frames, %llu CRC errors\n",
                static_cast<unsigned long long>(r.detections_sent),
                static_cast<unsigned long long>(r.depth_frames_sent),
                static_cast<unsigned long long>(r.socket_crc_errors));
    if (r.uart_faults.acted() > 0) {
        const sim::UartFaultCounters& u = r.uart_faults;
        std::printf(
            "  uart faults     to flight %llu corrupted, %llu lost; from flight %llu "
            "corrupted, %llu lost\n",
            static_cast<unsigned long long>(u.bytes_corrupted_tx),
            static_cast<unsigned long long>(u.bytes_lost_tx),
            static_cast<unsigned long long>(u.bytes_corrupted_rx),
            static_cast<unsigned long long>(u.bytes_lost_rx));
    }
    std::printf("  steps           %llu lockstep steps in %.1f s wall\n",
                static_cast<unsigned long long>(r.steps), r.wall_s);
}

}  // namespace kestrel::hil
