// The `backend` suite: the spatial-temporal back-end on sets of corridors. Scenarios are plain
// data (cubes + boundary states): seeded synthetic ones, and the corridors the search
// benchmark's queries produce (search_backend_scenario, suite_search.hpp).
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "backend/backend_config.hpp"
#include "platform_linux/bench/suites.hpp"
#include "traj/kinematic_state.hpp"

namespace kestrel::bench {

struct BackendCase {
    std::vector<Eigen::AlignedBox3d> corridor;  // consecutive cubes overlap
    traj::KinematicState start;
    traj::KinematicState end;
};

struct BackendScenario {
    std::string name;  // "synthetic_..." for generated corridors
    std::vector<BackendCase> cases;
};

// Seeded corridors shaped like a front-end's: cubes of 0.5-3 m grown around the segments of a
// random polyline, `min_cubes`..`max_cubes` of them; start moving along the first segment at
// 1-3 m/s, end moving along the last at 0-2 m/s.
BackendScenario synthetic_backend_scenario(const std::string& name, std::uint64_t seed,
                                           int case_count, int min_cubes, int max_cubes);

// Runs every case (the free space is the corridor union), timing `repetitions` runs of each
// and comparing the final cost with a run at ten times the budget. Returns one row.
nlohmann::json evaluate_backend_scenario(const BackendScenario& scenario,
                                         const backend::BackendConfig& config, int repetitions);

int run_backend_suite(const SuiteArgs& args, nlohmann::json& rows);

}  // namespace kestrel::bench
