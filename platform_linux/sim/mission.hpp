// One simulated mission in lockstep: the flight stack (the same object the flight binary runs)
// against the simulated autopilot, cameras, depth camera, world and target. Simulated time
// advances only here, one scheduler tick at a time, so a mission is reproducible bit for bit
// from its scenario, parameters and seed. Wall-clock figures (stage times) are measured on the
// side and reported apart.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "params/params.hpp"
#include "platform_linux/sim/fault_injector.hpp"
#include "platform_linux/sim/mission_trace.hpp"
#include "platform_linux/sim/scenario.hpp"
#include "tracker/tracker_types.hpp"

namespace kestrel::sim {

struct MissionProgress {
    double t = 0.0;  // mission time, s
    double duration = 0.0;
    const char* state = "";
    double distance = 0.0;  // horizontal, to the target
};

struct MissionOptions {
    bool ground_truth_prediction = false;  // the paper's protocol (also set by the scenario)
    bool measure_time = true;              // stage times from the wall clock
    bool keep_trace = true;                // samples for the report
    std::function<void(const MissionProgress&)> progress;       // about once per simulated second
    std::function<void(const tracker::CycleStatus&)> on_cycle;  // every planning cycle
    std::string log_path;                // flight log (docs/flight_log.md); empty: none
    std::uint64_t log_budget_bytes = 0;  // its byte budget; 0: the default (512 MiB)
};

struct StageStats {
    double median = 0.0;
    double p99 = 0.0;
    double max = 0.0;
};

struct TaskReport {
    std::string name;
    std::uint64_t runs = 0;
    std::uint64_t slips = 0;
    std::uint64_t overruns = 0;
    double max_ms = 0.0;
    double mean_ms = 0.0;
};

struct MissionResult {
    std::string name;
    std::uint64_t seed = 0;
    double duration_s = 0.0;             // mission time flown (after take-off)
    double tracking_rate = 0.0;          // share of time with horizontal distance < 3 m
    int collisions = 0;                  // contact episodes, leaving the arena included
    double min_clearance_m = 0.0;        // vehicle body to the nearest obstacle / arena surface
    double min_target_distance_m = 0.0;  // horizontal, vehicle to target
    double visible_share = 0.0;          // share of time some camera saw the target
    std::vector<std::pair<std::string, double>> state_seconds;
    // Work counters (deterministic).
    std::uint64_t plans = 0;
    std::uint64_t plans_committed = 0;
    std::uint64_t brakes = 0;
    std::uint64_t path_brakes = 0;  // of brakes: along the committed trajectory
    std::uint64_t safety_violations = 0;
    std::uint32_t expansions_max = 0;
    double expansions_median = 0.0;
    int backend_iterations_max = 0;
    std::uint64_t detections_used = 0;
    std::uint64_t depth_frames = 0;
    bool takeoff_completed = false;
    // Wall clock (not deterministic).
    StageStats predict_ms, front_ms, back_ms, total_ms;
    std::vector<TaskReport> tasks;
    double wall_s = 0.0;
    MissionTrace trace;
    FaultReport faults;  // the scenario's fault injection (docs/faults.md)
};

// The board's parameters with what a scenario decides: the vehicle's limits and take-off height,
// and the arena's walls as the geofence (shrunk by the body radius and the inflation margin).
// One place for the simulator and the HIL host.
Params mission_params(const Scenario& scenario, const World& world, const Params& board);

// Flies `scenario` with `params` (the board's defaults with overrides). Throws
// std::runtime_error only for scenarios that cannot be built.
MissionResult run_mission(const Scenario& scenario, const Params& params,
                          const MissionOptions& options);

}  // namespace kestrel::sim
