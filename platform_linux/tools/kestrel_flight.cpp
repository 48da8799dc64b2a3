// kestrel_flight: the flight executable. The FlightStack (tracker + task table) over the Linux
// HAL: the autopilot over MAVLink 2 on a serial port (TermiosUart + AutopilotDriver) and the
// POSIX clock - or, with --hil-socket, the HIL host's lockstep clock, detections and depth
// frames (docs/hil.md). SIGINT / SIGTERM command a hold (--land-on-exit: a landing) and wait
// for the autopilot's answer before exiting.
// Exit codes: 0 normal end, 1 run-time failure, 2 set-up error (arguments, parameter file,
// device, HIL socket, an autopilot that does not answer).
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <string>

#include "board_config.hpp"
#include "link/autopilot_driver.hpp"
#include "platform_linux/camera/sensor_rig.hpp"
#include "platform_linux/common/footprint.hpp"
#include "platform_linux/common/params_file.hpp"
#include "platform_linux/hil/hil_flight_io.hpp"
#include "platform_linux/link/lane_thread.hpp"
#include "platform_linux/link/posix_clock.hpp"
#include "platform_linux/link/realtime.hpp"
#include "platform_linux/link/termios_uart.hpp"
#include "platform_linux/log/recording_hal.hpp"
#include "tracker/flight_stack.hpp"
#include "tracker/tracker_capacities.hpp"

namespace {

using namespace kestrel;
using Stack = tracker::FlightStack<tracker::BoardCapacities>;

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

struct Args {
    std::string params_path;
    std::string uart = board::kAutopilotUart;
    int baud = 921600;
    std::string hil_socket;
    std::string sensors_path = camera::board_sensor_rig_path();
    bool no_sensors = false;  // fly without cameras (bench tests of the link)
    bool no_rt = false;
    bool start = false;
    bool land_on_exit = false;
    double duration_s = -1.0;
    double link_timeout_s = 10.0;  // on the flight clock (simulated time under HIL)
    std::string log_path;          // flight log (docs/flight_log.md); empty: none
    double log_budget_mb = 512.0;
    bool inline_planning = false;  // both scheduler lanes in the main thread
};

void usage() {
    std::cerr << "usage: kestrel_flight [--params FILE] [--uart DEVICE] [--baud N]\n"
                 "         [--hil-socket PATH] [--sensors FILE | --no-sensors] [--no-rt]\n"
                 "         [--start] [--duration S]\n"
                 "         [--land-on-exit] [--link-timeout S]\n"
                 "         [--log FILE [--log-budget-mb N]] [--inline-planning]\n";
}

bool number(const char* text, double& out) {
    char* end = nullptr;
    out = std::strtod(text, &end);
    return end != text && *end == '\0';
}

int parse(int argc, char** argv, Args& a) {
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        const bool has = i + 1 < argc;
        double v = 0.0;
        if (arg == "--params" && has)
            a.params_path = argv[++i];
        else if (arg == "--uart" && has)
            a.uart = argv[++i];
        else if (arg == "--baud" && has && number(argv[++i], v) && v > 0)
            a.baud = static_cast<int>(v);
        else if (arg == "--hil-socket" && has)
            a.hil_socket = argv[++i];
        else if (arg == "--sensors" && has)
            a.sensors_path = argv[++i];
        else if (arg == "--no-sensors")
            a.no_sensors = true;
        else if (arg == "--no-rt")
            a.no_rt = true;
        else if (arg == "--inline-planning")
            a.inline_planning = true;
        else if (arg == "--start")
            a.start = true;
        else if (arg == "--land-on-exit")
            a.land_on_exit = true;
        else if (arg == "--duration" && has && number(argv[++i], v) && v > 0)
            a.duration_s = v;
        else if (arg == "--link-timeout" && has && number(argv[++i], v) && v > 0)
            a.link_timeout_s = v;
        else if (arg == "--log" && has)
            a.log_path = argv[++i];
        else if (arg == "--log-budget-mb" && has && number(argv[++i], v) && v > 0)
            a.log_budget_mb = v;
        else {
            std::cerr << "kestrel_flight: bad argument `" << arg << "`\n";
            usage();
            return 2;
        }
    }
    return 0;
}

// Core messages to the console, stamped with the flight clock.
class ConsoleLog final : public hal::Log {
  public:
    explicit ConsoleLog(const hal::Clock& clock) : clock_(clock) {}
    void write(hal::LogLevel level, const char* message) override {
        static const char* const kNames[] = {"debug", "info", "warn", "error"};
        std::printf("[%9.3f] %s: %s\n", clock_.now().seconds(), kNames[static_cast<int>(level) & 3],
                    message);
        std::fflush(stdout);
    }

  private:
    const hal::Clock& clock_;
};

// --no-sensors: the tracker sees no target and an unchanging map (link bench tests).
class NoCameras final : public hal::TargetCameras {
  public:
    std::size_t poll(IVector<hal::TargetDetection>&) override { return 0; }
    Result<Eigen::Isometry3d> extrinsic(std::uint8_t) const override { return Status::kNotFound; }
};

// The board's sensor rig (docs/cameras.md): the target cameras' workers are started and the
// depth camera opened before anything else, so a missing device stops the start-up (exit 2).
struct Sensors {
    std::unique_ptr<camera::CameraArray> cameras;
    std::unique_ptr<camera::V4l2DepthCamera> depth;
    std::string description = "none";
};

bool start_sensors(const std::string& path, Sensors& out, std::string& error) {
    camera::SensorRig rig;
    if (!camera::load_sensor_rig(path, rig, error)) return false;
    out.cameras = std::make_unique<camera::CameraArray>(rig.array);
    for (const camera::RigCamera& c : rig.cameras) {
        if (!out.cameras->add_camera(c.setup, std::make_unique<camera::V4l2FrameSource>(c.capture)))
            return error = path + ": " + out.cameras->error(), false;
    }
    if (!rig.cameras.empty() && !out.cameras->start())
        return error = "target cameras: " + out.cameras->error(), false;
    out.description = std::to_string(rig.cameras.size()) + " V4L2 camera(s) from " + path;
    if (rig.has_depth) {
        out.depth = std::make_unique<camera::V4l2DepthCamera>(rig.depth);
        if (!out.depth->open()) return error = "depth camera: " + out.depth->error(), false;
    }
    return true;
}

void print_summary(const Args& a, const link::LinkConfig& lc, const Stack& stack,
                   const std::string& params, const platform::RealtimeReport& rt,
                   const char* cameras, const char* depth, const char* planning) {
    std::cout << "kestrel_flight on board " << board::kName << " (" << board::kArch << ")\n";
    platform::print_board_footprint(std::cout);
    std::cout << "flight stack object: " << sizeof(Stack) / 1024 << " KiB, allocated once\n"
              << "parameters: " << platform::board_params_path()
              << (params.empty() ? "" : " + " + params) << "\n"
              << "autopilot: " << a.uart << " @ " << a.baud << " baud, "
              << link::to_string(lc.autopilot) << " protocol\n"
              << "clock: " << (a.hil_socket.empty() ? "POSIX monotonic" : "HIL lockstep (socket)")
              << "\ntarget cameras: " << cameras << "\ndepth camera: " << depth << "\n"
              << "real time: " << rt.summary() << "\n"
              << "planning lane: " << planning << "\n"
              << "task table (tick " << stack.scheduler().tick_period().us() << " us):\n";
    const auto& s = stack.scheduler();
    for (std::size_t i = 0; i < s.task_count(); ++i) {
        std::printf("  %-9s %4u Hz  budget %5u us  priority %u  %s lane\n", s.spec(i).name,
                    s.spec(i).rate_hz, s.spec(i).budget_us, s.spec(i).priority,
                    s.spec(i).lane == sched::kPlanningLane ? "planning" : "control");
    }
    std::fflush(stdout);
}

// Run-time accounting: what each task cost and whether the table kept its rates.
void print_tasks(const sched::SchedulerBase& s, bool threaded) {
    std::printf("scheduler: %llu ticks, %llu tick overruns%s\n",
                static_cast<unsigned long long>(s.tick_stats().ticks),
                static_cast<unsigned long long>(s.tick_stats().tick_overruns),
                threaded ? " (control lane)" : "");
    if (threaded) {
        const sched::TickStats& p = s.tick_stats(sched::kPlanningLane);
        std::printf("planning lane: %llu ticks, %llu over its %u us budget, longest %lld us\n",
                    static_cast<unsigned long long>(p.ticks),
                    static_cast<unsigned long long>(p.tick_overruns),
                    s.lane_budget_us(sched::kPlanningLane), static_cast<long long>(p.max_tick_us));
    }
    for (std::size_t i = 0; i < s.task_count(); ++i) {
        const sched::TaskStats& t = s.stats(i);
        std::printf(
            "  %-9s runs %8llu  slips %6llu  overruns %6llu  lost periods %5llu  "
            "mean %7.1f us  max %7lld us (budget %u)\n",
            s.spec(i).name, static_cast<unsigned long long>(t.runs),
            static_cast<unsigned long long>(t.slips), static_cast<unsigned long long>(t.overruns),
            static_cast<unsigned long long>(t.skipped_periods), t.mean_us(),
            static_cast<long long>(t.max_us), s.spec(i).budget_us);
    }
    std::fflush(stdout);
}

const char* mode_name(hal::FlightMode m) {
    switch (m) {
        case hal::FlightMode::kManual:
            return "manual";
        case hal::FlightMode::kOffboard:
            return "offboard";
        case hal::FlightMode::kHold:
            return "hold";
        case hal::FlightMode::kLand:
            return "land";
        case hal::FlightMode::kUnknown:
            break;
    }
    return "unknown";
}

void print_link(const link::AutopilotDriver& d, Timestamp now) {
    const hal::LinkHealth h = d.health();
    std::printf("[%9.3f] link %s: mode %s, %s, %llu frames, %llu CRC errors, %llu dropped\n",
                now.seconds(), h.connected ? "up" : "DOWN", mode_name(d.mode()),
                d.armed() ? "armed" : "disarmed",
                static_cast<unsigned long long>(d.parser_counters().frames_ok),
                static_cast<unsigned long long>(d.parser_counters().crc_errors),
                static_cast<unsigned long long>(h.frames_dropped));
    std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
    Args a;
    if (parse(argc, argv, a) != 0) return 2;
    std::signal(SIGPIPE, SIG_IGN);
    struct sigaction sa {};
    sa.sa_handler = on_signal;
    sigaction(SIGINT, &sa, nullptr);  // no SA_RESTART: blocking waits return EINTR
    sigaction(SIGTERM, &sa, nullptr);

    Params params;
    std::string error;
    if (!platform::load_params_file(platform::board_params_path(), params, error) ||
        (!a.params_path.empty() && !platform::load_params_file(a.params_path, params, error))) {
        std::cerr << "kestrel_flight: bad parameter file: " << error << "\n";
        return 2;
    }
    const bool use_hil = !a.hil_socket.empty();
    Sensors sensors;
    if (!use_hil && !a.no_sensors && !start_sensors(a.sensors_path, sensors, error)) {
        std::cerr << "kestrel_flight: " << error << " (--no-sensors flies without them)\n";
        return 2;
    }
    const link::LinkConfig link_config = link::LinkConfig::from_params(params);
    const tracker::TrackerConfig tracker_config = tracker::TrackerConfig::from_params(params);
    if (link_config.validate() != Status::kOk || tracker_config.validate() != Status::kOk) {
        std::cerr << "kestrel_flight: the parameters do not make a valid configuration\n";
        return 2;
    }

    platform::TermiosUart serial;
    platform::TermiosUartOptions uart_options;
    uart_options.device = a.uart;
    uart_options.baud = a.baud;
    if (serial.open(uart_options) != platform::UartOpenStatus::kOk) {
        std::cerr << "kestrel_flight: autopilot UART: " << serial.error() << "\n";
        return 2;
    }
    hil::CountingUart uart(serial, serial.fd());

    platform::PosixClock posix_clock;
    hil::SocketClock socket_clock;
    const hal::Clock& clock = use_hil ? static_cast<const hal::Clock&>(socket_clock) : posix_clock;
    hil::SocketTargetCameras socket_cameras;
    hil::SocketDepthCamera socket_depth;
    hil::FlightEndpoint endpoint(socket_cameras, socket_depth);
    if (use_hil && !endpoint.connect(a.hil_socket, 30.0, error)) {
        std::cerr << "kestrel_flight: " << error << "\n";
        return 2;
    }
    NoCameras no_cameras;
    hal::TargetCameras& cameras = use_hil ? static_cast<hal::TargetCameras&>(socket_cameras)
                                  : sensors.cameras
                                      ? static_cast<hal::TargetCameras&>(*sensors.cameras)
                                      : no_cameras;
    hal::DepthCamera* depth = sensors.depth.get();
    if (use_hil) depth = socket_depth.configured() ? &socket_depth : nullptr;

    link::AutopilotDriver driver(uart, clock, link_config);
    ConsoleLog log(clock);
    // --log: the stack sees the recording decorators (docs/flight_log.md).
    flightlog::FlightRecorder flight_log;
    const bool logging = !a.log_path.empty();
    if (logging) {
        flightlog::FlightRecorder::Options log_options;
        log_options.path = a.log_path;
        log_options.source = "kestrel_flight";
        log_options.budget_bytes = static_cast<std::uint64_t>(a.log_budget_mb * 1048576.0);
        if (!flight_log.open(log_options, params, clock, driver, cameras, depth, &log, error)) {
            std::cerr << "kestrel_flight: flight log: " << error << "\n";
            return 2;
        }
    }
    auto stack = flightlog::make_stack<Stack>(logging ? &flight_log : nullptr, clock, driver,
                                              cameras, depth, &log);  // the one allocation
    if (stack->configure(tracker_config) != Status::kOk) {
        const std::array<double, 2> window = tracker::replan_latency_window(tracker::TaskRates());
        std::cerr << "kestrel_flight: the task table or tracker configuration is invalid (on "
                  << board::kName << " tracker_replan_latency_s must lie in [" << window[0] << ", "
                  << window[1] << "] s)\n";
        return 2;
    }
    if (use_hil) stack->set_stopwatch(&posix_clock);  // stage times in wall time, not sim time
    if (logging) {
        // Stage timing reads the POSIX clock unrecorded: the log holds only the scheduler's
        // own clock reads (without a stopwatch it would time tasks on the recorded clock).
        stack->set_stopwatch(&posix_clock);
        stack->set_observer(flight_log.observer(nullptr));
    }
    platform::RealtimeOptions rt_options;
    rt_options.no_rt = a.no_rt;
    const platform::RealtimeReport rt = platform::setup_realtime(rt_options);
    for (const std::string& w : rt.warnings) std::cerr << "warning: " << w << "\n";
    const std::string camera_text =
        use_hil ? std::to_string(socket_cameras.cameras()) + " over the HIL socket"
                : sensors.description;
    // The planning lane has a thread of its own, so a long plan never delays a setpoint; in
    // lockstep (HIL) and while logging (a log holds one sequence of hal reads) both lanes
    // share the main thread.
    const bool threaded = !use_hil && !logging && !a.inline_planning;
    const char* planning_text = threaded  ? "own thread, below the control lane"
                                : use_hil ? "inline (HIL lockstep)"
                                : logging ? "inline (flight log: one sequence of hal reads)"
                                          : "inline (--inline-planning)";
    print_summary(a, link_config, *stack, a.params_path, rt, camera_text.c_str(),
                  use_hil && depth != nullptr ? "HIL socket"
                  : depth != nullptr          ? "V4L2 Z16"
                                              : "none (the map stays empty)",
                  planning_text);

    enum class Phase { kConnecting, kRunning, kStopping } phase = Phase::kConnecting;
    const Duration period = stack->scheduler().tick_period();
    Timestamp now = clock.now();
    const Timestamp started = now;
    Timestamp running_since, stop_deadline, next_tick = now;
    std::uint64_t steps = 0;
    const hal::AutopilotCommand exit_command =
        a.land_on_exit ? hal::AutopilotCommand::kLand : hal::AutopilotCommand::kHold;
    int exit_code = 0;
    bool ended = false;
    platform::LaneThread planning;
    if (threaded) {
        std::string warning;
        planning.start(
            posix_clock, period, [&stack]() { stack->tick_lane(sched::kPlanningLane); }, 10,
            warning);
        if (!warning.empty()) std::cerr << "warning: " << warning << "\n";
    }
    while (true) {
        if (use_hil) {
            hil::TimeStep step;
            const hil::StepEvent e = endpoint.wait_step(step, 60.0);
            // A signal: the hold is commanded at the next step (the host keeps the time).
            if (e == hil::StepEvent::kInterrupted) continue;
            if (e == hil::StepEvent::kEnd) {
                ended = true;
                break;
            }
            if (e == hil::StepEvent::kFailed) {
                std::cerr << "kestrel_flight: " << endpoint.error() << "\n";
                exit_code = 1;
                break;
            }
            socket_clock.set(step.t);
            if (!uart.wait_received(step.link_bytes, 30.0)) {
                std::cerr << "kestrel_flight: the host's MAVLink bytes did not arrive\n";
                exit_code = 1;
                break;
            }
        } else {
            posix_clock.sleep_until(next_tick);
            next_tick = next_tick + period;
            if (clock.now() > next_tick + period * 10) next_tick = clock.now();  // no burst
        }
        now = clock.now();
        ++steps;
        driver.service(now);
        if (phase != Phase::kStopping) {
            if (threaded)
                stack->tick_lane(sched::kControlLane);
            else
                stack->tick();
        }
        if (use_hil) endpoint.send_ack(hil::Ack{now, uart.bytes_written()});

        if (phase == Phase::kConnecting) {
            if (driver.health().connected) {
                phase = Phase::kRunning;
                running_since = now;
                print_link(driver, now);
                if (a.start && logging)
                    flight_log.command(stack->tracker(), flightlog::TrackerCommand::kStartTracking);
                else if (a.start && threaded)
                    (void)stack->queue_command(tracker::TrackerCommand::kStartTracking);
                else if (a.start)
                    stack->tracker().command_start_tracking();
            } else if ((now - started).seconds() > a.link_timeout_s) {
                std::cerr << "kestrel_flight: the autopilot on " << a.uart
                          << " did not answer within " << a.link_timeout_s
                          << " s (no HEARTBEAT and state; check wiring, baud and MAV_n_CONFIG)\n";
                return 2;
            }
        }
        const bool duration_over = phase == Phase::kRunning && a.duration_s > 0 &&
                                   (now - running_since).seconds() >= a.duration_s;
        if ((g_stop || duration_over) && phase != Phase::kStopping) {
            std::printf("[%9.3f] %s: commanding %s\n", now.seconds(),
                        g_stop ? "signal" : "duration reached", a.land_on_exit ? "land" : "hold");
            if (driver.command(exit_command) != Status::kOk)
                std::cerr << "kestrel_flight: the exit command could not be queued (link down)\n";
            phase = Phase::kStopping;
            planning.stop();  // nothing it plans is flown any more
            stop_deadline = now + Duration::from_seconds(3.0);
        }
        if (phase == Phase::kStopping &&
            (driver.outcome(exit_command) != link::CommandOutcome::kPending ||
             now > stop_deadline)) {
            std::printf("[%9.3f] exit command: %s\n", now.seconds(),
                        link::to_string(driver.outcome(exit_command)));
            break;
        }
    }

    planning.stop();
    print_link(driver, now);
    const auto& c = driver.counters();
    std::printf("tracker: %s, %llu plans committed, %llu detections used, %llu depth frames\n",
                tracker::to_string(stack->tracker().state()),
                static_cast<unsigned long long>(stack->tracker().counters().plans_committed),
                static_cast<unsigned long long>(stack->tracker().counters().detections_used),
                static_cast<unsigned long long>(stack->tracker().counters().depth_frames));
    print_tasks(stack->scheduler(), threaded);
    std::printf("driver: %llu setpoints, %llu commands (%llu failed), %llu timesync samples\n",
                static_cast<unsigned long long>(c.setpoints_sent),
                static_cast<unsigned long long>(c.commands_sent),
                static_cast<unsigned long long>(c.commands_failed),
                static_cast<unsigned long long>(c.timesync_samples));
    if (use_hil && ended) {
        hil::Stats stats;
        stats.frames_received = driver.parser_counters().frames_ok;
        stats.crc_errors = driver.parser_counters().crc_errors;
        stats.frames_dropped = driver.health().frames_dropped;
        stats.bytes_read = c.bytes_read;
        stats.setpoints_sent = c.setpoints_sent;
        stats.tx_overflows = c.tx_overflows;
        stats.steps = steps;
        stats.tracker_state = static_cast<std::uint8_t>(stack->tracker().state());
        endpoint.send_stats(stats);
    }
    return exit_code;
}
