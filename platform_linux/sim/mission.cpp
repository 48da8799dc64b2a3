#include "platform_linux/sim/mission.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>

#include "hal/fakes.hpp"
#include "platform_linux/common/percentile.hpp"
#include "platform_linux/common/steady_clock.hpp"
#include "platform_linux/log/recording_hal.hpp"
#include "platform_linux/log/sim_records.hpp"
#include "platform_linux/sim/collision.hpp"
#include "platform_linux/sim/fault_sensors.hpp"
#include "platform_linux/sim/mission_report.hpp"
#include "platform_linux/sim/sim_autopilot.hpp"
#include "platform_linux/sim/sim_depth_camera.hpp"
#include "platform_linux/sim/sim_target_cameras.hpp"
#include "tracker/flight_stack.hpp"
#include "tracker/tracker_capacities.hpp"

namespace kestrel::sim {

namespace {

using Stack = tracker::FlightStack<tracker::BoardCapacities>;
constexpr Duration kTick = Duration::from_ms(5);  // the scheduler's 200 Hz
constexpr double kTrackingThreshold = 3.0;        // m, the paper's r_t
constexpr double kTakeoffTimeout = 20.0;          // s of simulated time to get airborne

// The target's true future as a prediction (the ground-truth protocol): a least-squares
// degree-7 polynomial through samples of the next 2.5 s.
predict::TargetPrediction true_future(const TargetPath& path, double mission_t, Timestamp now) {
    constexpr int kDegree = predict::TargetPrediction::kMaxDegree;
    constexpr int kSamples = 26;
    constexpr double kHorizon = 2.5;
    Eigen::Matrix<double, kSamples, kDegree + 1> a;
    Eigen::Matrix<double, kSamples, 3> b;
    for (int i = 0; i < kSamples; ++i) {
        const double dt = kHorizon * i / (kSamples - 1);
        double power = 1.0;
        for (int j = 0; j <= kDegree; ++j) {
            a(i, j) = power;
            power *= dt;
        }
        b.row(i) = path.position(mission_t + dt).transpose();
    }
    const predict::TargetPrediction::Coefficients c = a.colPivHouseholderQr().solve(b);
    predict::TargetPrediction prediction;
    prediction.set(now, kDegree, c, now, now + Duration::from_seconds(kHorizon),
                   predict::PredictionQuality::kGood);
    return prediction;
}

StageStats stage_stats(std::vector<double> v) {
    StageStats s;
    if (v.empty()) return s;
    std::sort(v.begin(), v.end());
    s.median = platform::percentile_sorted(v, 0.5);
    s.p99 = platform::percentile_sorted(v, 0.99);
    s.max = v.back();
    return s;
}

// Where the target is: it waits at its start while the vehicle takes off.
struct MissionClock {
    Timestamp start;
    bool started = false;
    double t(Timestamp now) const { return started ? (now - start).seconds() : 0.0; }
};

}  // namespace

Params mission_params(const Scenario& scenario, const World& world, const Params& board) {
    Params params = board;
    params.search_max_speed = std::max(params.search_max_speed, scenario.uav.v_max);
    params.backend_max_speed = scenario.uav.v_max;
    params.backend_max_accel = scenario.uav.a_max;
    params.search_max_accel = std::max(params.search_max_accel, scenario.uav.a_max);
    params.tracker_takeoff_height_m = scenario.uav.start.z() - world.config().bounds_min.z();
    const double wall_margin = scenario.uav.radius + params.map_inflation_radius;
    params.tracker_fence_min_x = world.config().bounds_min.x() + wall_margin;
    params.tracker_fence_min_y = world.config().bounds_min.y() + wall_margin;
    params.tracker_fence_max_x = world.config().bounds_max.x() - wall_margin;
    params.tracker_fence_max_y = world.config().bounds_max.y() - wall_margin;
    params.tracker_max_altitude_m =
        std::min(params.tracker_max_altitude_m, world.config().bounds_max.z() - wall_margin);
    return params;
}

MissionResult run_mission(const Scenario& scenario, const Params& params_in,
                          const MissionOptions& options) {
    const auto wall_start = std::chrono::steady_clock::now();
    ScenarioSetup setup = build_scenario(scenario);
    const World& world = setup.world;
    const TargetPath& target = *setup.target;

    const Params params = mission_params(scenario, world, params_in);
    tracker::TrackerConfig config = tracker::TrackerConfig::from_params(params);

    hal::ManualClock clock;
    const Eigen::Vector3d ground_start(scenario.uav.start.x(), scenario.uav.start.y(),
                                       world.config().bounds_min.z());
    const Eigen::Vector3d to_target = target.position(0.0) - scenario.uav.start;
    const double start_yaw = std::atan2(to_target.y(), to_target.x());
    SimAutopilotConfig autopilot_config;
    autopilot_config.vehicle.ground_z = world.config().bounds_min.z();
    SimAutopilot autopilot(autopilot_config, ground_start, start_yaw, clock.now());

    SimTargetCamerasConfig camera_config;
    camera_config.noise_sigma_m = scenario.sensing.detection_noise_m;
    camera_config.dropout = scenario.sensing.dropout;
    camera_config.seed = scenario.seed * 7919 + 17;
    SimTargetCameras cameras(world, camera_config);
    SimDepthCameraConfig depth_config;
    depth_config.pixel_skip = params.map_pixel_skip;
    SimDepthCamera depth(world, depth_config);
    CollisionChecker collision(world);
    FaultInjector faults(scenario.faults, scenario.seed);
    FaultyTargetCameras faulty_cameras(cameras, faults);
    FaultyDepthCamera faulty_depth(depth, faults);

    platform::SteadyClock wall;
    hal::FakeLog<32> log;
    // Flight log (docs/flight_log.md): the stack then sees the recording decorators.
    std::unique_ptr<flightlog::FlightRecorder> flight_log;
    if (!options.log_path.empty()) {
        flight_log = std::make_unique<flightlog::FlightRecorder>();
        flightlog::FlightRecorder::Options log_options;
        log_options.path = options.log_path;
        log_options.source = "kestrel_sim";
        if (options.log_budget_bytes > 0) log_options.budget_bytes = options.log_budget_bytes;
        std::string log_error;
        if (!flight_log->open(log_options, params, clock, autopilot, faulty_cameras, &faulty_depth,
                              nullptr, log_error))
            throw std::runtime_error("flight log: " + log_error);
        flightlog::record_sim_world(flight_log->writer(), scenario.name, world);
    }
    auto stack = flightlog::make_stack<Stack>(flight_log.get(), clock, autopilot, faulty_cameras,
                                              &faulty_depth, &log);
    if (stack->configure(config) != Status::kOk) {
        const std::array<double, 2> window = tracker::replan_latency_window(tracker::TaskRates());
        throw std::runtime_error(
            "the parameters do not make a valid tracker configuration (on this board "
            "tracker_replan_latency_s must lie in [" +
            std::to_string(window[0]) + ", " + std::to_string(window[1]) + "] s)");
    }
    auto& tracker = stack->tracker();
    if (options.measure_time) stack->set_stopwatch(&wall);
    if (!options.measure_time && flight_log) stack->set_stopwatch(&clock);  // unrecorded reads
    const bool ground_truth =
        options.ground_truth_prediction || scenario.sensing.ground_truth_prediction;

    MissionResult result;
    result.name = scenario.name;
    result.seed = scenario.seed;
    MissionTrace& trace = result.trace;
    trace.name = scenario.name;
    trace.obstacles = world.obstacles();
    trace.bounds_min = world.config().bounds_min;
    trace.bounds_max = world.config().bounds_max;
    for (int s = 0; s < static_cast<int>(tracker::TrackerState::kCount); ++s)
        trace.state_names.emplace_back(to_string(static_cast<tracker::TrackerState>(s)));
    trace.tracking_distance_m = kTrackingThreshold;

    struct Recorder final : tracker::CycleObserver {
        std::vector<double> predict, front, back, total, expansions;
        int iterations_max = 0;
        std::uint64_t plans = 0;
        std::vector<PlanTiming>* timings = nullptr;
        const std::function<void(const tracker::CycleStatus&)>* forward = nullptr;
        FaultInjector* faults = nullptr;
        void on_cycle(const tracker::CycleStatus& s) override {
            if (forward != nullptr && *forward) (*forward)(s);
            if (faults != nullptr) faults->on_cycle(s);
            if (s.outcome == tracker::PlanOutcome::kNotPlanned) return;
            ++plans;
            predict.push_back(s.predict_us * 1e-3);
            front.push_back(s.front_us * 1e-3);
            back.push_back(s.back_us * 1e-3);
            total.push_back((s.total_us + s.predict_us) * 1e-3);
            expansions.push_back(s.expansions);
            iterations_max = std::max(iterations_max, s.backend_iterations);
            if (timings != nullptr) {
                timings->push_back(PlanTiming{s.stamp.seconds(), s.predict_us * 1e-3,
                                              s.front_us * 1e-3, s.back_us * 1e-3,
                                              (s.total_us + s.predict_us) * 1e-3});
            }
        }
    } recorder;
    if (options.keep_trace) recorder.timings = &trace.plans;
    recorder.forward = &options.on_cycle;
    recorder.faults = &faults;
    const std::function<void(Timestamp)> fail_planner = [&tracker, &flight_log](Timestamp until) {
        if (flight_log) flightlog::record_planner_failure(flight_log->writer(), until);
        tracker.inject_planner_failure(until);
    };
    stack->set_observer(flight_log ? flight_log->observer(&recorder) : &recorder);

    if (flight_log)
        flight_log->command(tracker, flightlog::TrackerCommand::kStartTracking);
    else
        tracker.command_start_tracking();
    MissionClock mission;
    const Timestamp takeoff_deadline = clock.now() + Duration::from_seconds(kTakeoffTimeout);
    std::array<double, static_cast<std::size_t>(tracker::TrackerState::kCount)> state_time{};
    const double dt = kTick.seconds();
    double tracked = 0.0, visible = 0.0, flown = 0.0;
    double min_clearance = 1e9, min_distance = 1e9;
    bool in_contact = false;
    int ticks = 0;
    double next_progress = 0.0;

    while (true) {
        clock.advance(kTick);
        const Timestamp now = clock.now();
        const tracker::TrackerState state = tracker.state();
        if (!mission.started && (state == tracker::TrackerState::kWaitForTarget ||
                                 state == tracker::TrackerState::kTracking)) {
            mission.start = now;
            mission.started = true;
            result.takeoff_completed = true;
        }
        if (!mission.started && now > takeoff_deadline) break;
        const double t = mission.t(now);
        if (mission.started && t > scenario.duration_s) break;

        autopilot.step(now);
        faults.step(mission.started, t, now, autopilot, fail_planner);
        faults.observe(autopilot.health().connected, autopilot.vehicle().velocity().norm());
        const Vehicle& vehicle = autopilot.vehicle();
        const map::BodyPose pose{vehicle.position(), vehicle.orientation()};
        const Eigen::Vector3d target_p = target.position(t);
        cameras.update(now, pose, target_p);
        depth.update(now, pose, target_p);
        if (ground_truth && flight_log)
            flight_log->external_prediction(tracker, true_future(target, t, now), now);
        else if (ground_truth)
            tracker.set_external_prediction(true_future(target, t, now), now);
        stack->tick();

        if (!mission.started) continue;
        ++ticks;
        flown += dt;
        state_time[static_cast<std::size_t>(state)] += dt;
        const double distance = (target_p - vehicle.position()).head<2>().norm();
        if (distance < kTrackingThreshold) tracked += dt;
        min_distance = std::min(min_distance, distance);
        bool seen = false;
        for (int c = 0; c < SimTargetCamerasConfig::kCameras && !seen; ++c)
            seen = cameras.sees(c, pose, target_p);
        if (seen) visible += dt;
        const double clearance = collision.clearance(vehicle.position()) - scenario.uav.radius;
        min_clearance = std::min(min_clearance, clearance);
        const bool contact = collision.sphere_collides(vehicle.position(), scenario.uav.radius);
        if (contact && !in_contact) ++result.collisions;
        in_contact = contact;
        if (options.keep_trace && ticks % 20 == 0) {
            trace.samples.push_back(TraceSample{t, target_p, vehicle.position(),
                                                static_cast<int>(state), distance, seen, clearance,
                                                vehicle.yaw()});
            if (flight_log)
                flightlog::record_sim_sample(flight_log->writer(), trace.samples.back());
        }
        if (options.progress && t >= next_progress) {
            options.progress(MissionProgress{t, scenario.duration_s, to_string(state), distance});
            next_progress += 1.0;
        }
    }

    result.duration_s = flown;
    result.tracking_rate = flown > 0.0 ? tracked / flown : 0.0;
    result.visible_share = flown > 0.0 ? visible / flown : 0.0;
    result.min_clearance_m = flown > 0.0 ? min_clearance : 0.0;
    result.min_target_distance_m = flown > 0.0 ? min_distance : 0.0;
    for (std::size_t s = 0; s < state_time.size(); ++s) {
        if (state_time[s] > 0.0)
            result.state_seconds.emplace_back(trace.state_names[s], state_time[s]);
    }
    const auto& counters = tracker.counters();
    result.plans = recorder.plans;
    result.plans_committed = counters.plans_committed;
    result.brakes = counters.brakes;
    result.path_brakes = counters.path_brakes;
    result.safety_violations = counters.safety_violations;
    result.detections_used = counters.detections_used;
    result.depth_frames = counters.depth_frames;
    result.backend_iterations_max = recorder.iterations_max;
    result.faults = std::move(faults.report());
    collect_kestrel_counts(tracker, result.faults.counted);
    result.faults.counted.link_frames_dropped = autopilot.health().frames_dropped;
    if (!recorder.expansions.empty()) {
        const StageStats e = stage_stats(recorder.expansions);
        result.expansions_median = e.median;
        result.expansions_max = static_cast<std::uint32_t>(e.max);
    }
    result.predict_ms = stage_stats(recorder.predict);
    result.front_ms = stage_stats(recorder.front);
    result.back_ms = stage_stats(recorder.back);
    result.total_ms = stage_stats(recorder.total);
    const auto& scheduler = stack->scheduler();
    for (std::size_t i = 0; i < scheduler.task_count(); ++i) {
        const auto& s = scheduler.stats(i);
        result.tasks.push_back(TaskReport{scheduler.spec(i).name, s.runs, s.slips, s.overruns,
                                          static_cast<double>(s.max_us) * 1e-3,
                                          s.mean_us() * 1e-3});
    }
    result.wall_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    if (flight_log) {
        flightlog::record_sim_summary(flight_log->writer(), mission_report_json(result));
        flight_log->close();
    }
    return result;
}

}  // namespace kestrel::sim
