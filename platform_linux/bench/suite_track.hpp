// The `track` suite of kestrel_bench: the paper's Table II by closed-loop simulated missions
// (platform_linux/sim/mission.hpp), one row per target scenario (simple / medium / hard).
// Register as {"track", "...", kestrel::bench::run_track_suite}.
//
// Flags: --scenario simple|medium|hard|all (all), --missions N (200; --quick: 3), --shard i/n
// (the missions k with k % n == i), --missions-out FILE (one JSON line per mission, per-cycle
// planning times included, so shards can be merged exactly), --merge FILE... (rows from such
// files, nothing is flown), --ground-truth-prediction (the paper's protocol; default: closed
// loop on Kestrel's own prediction), --duration S (40), --jobs N (1; rows do not depend on it),
// --params FILE (a parameter file in place of the board's defaults.params, as in kestrel_sim).
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "suite_track_options.hpp"
#include "suites.hpp"

namespace kestrel::bench {

int run_track_suite(const SuiteArgs& args, nlohmann::json& rows);

// The seed of mission `mission` of scenario `scenario_index` (kTargetScenarios order): the same
// in every run and every shard.
std::uint64_t track_mission_seed(int scenario_index, int mission);

// True for the row and mission-line keys that hold wall-clock figures (t_*_ms_*, wall_s,
// sim_speed_x_real_time, cycles_us); every other field is deterministic.
bool track_key_is_wall_clock(const std::string& key);

}  // namespace kestrel::bench
