// Simulation scenarios: the JSON file format of docs/scenarios.md, its parser (nlohmann-json;
// exceptions stay inside), the built-in default scenario, and the World and TargetPath a
// scenario describes.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "platform_linux/sim/fault_spec.hpp"
#include "platform_linux/sim/target_path.hpp"
#include "platform_linux/sim/waypoint_target.hpp"
#include "platform_linux/sim/world.hpp"

namespace kestrel::sim {

struct RandomForestSpec {
    int count = 140;
    double radius_min = 0.2;
    double radius_max = 0.5;
    double height_min = 1.5;
    double height_max = 3.0;
    double min_gap = 0.8;
};

struct WorldSpec {
    Eigen::Vector3d bounds_min = Eigen::Vector3d(-10.0, -10.0, 0.0);
    Eigen::Vector3d bounds_max = Eigen::Vector3d(10.0, 10.0, 3.0);
    std::vector<Obstacle> obstacles;                // explicit ones
    std::optional<RandomForestSpec> random_forest;  // generated only when present
};

struct RandomTargetSpec {
    double mean_speed = 1.5;
    double max_speed = 2.9;
    double max_acc = 3.0;
    double height = 1.2;
};

struct TargetSpec {
    enum class Kind : std::uint8_t { kWaypoints, kRandom };
    Kind kind = Kind::kRandom;
    std::vector<Waypoint> waypoints;  // kWaypoints
    RandomTargetSpec random;          // kRandom
};

struct UavSpec {
    Eigen::Vector3d start = Eigen::Vector3d(-1.5, 0.0, 1.5);
    double v_max = 4.0;
    double a_max = 5.0;
    double radius = 0.2;
};

struct SensingSpec {
    double detection_noise_m = 0.05;
    double dropout = 0.0;
    bool ground_truth_prediction = false;
};

struct Scenario {
    std::string name;
    std::uint64_t seed = 0;
    double duration_s = 40.0;
    WorldSpec world;
    TargetSpec target;
    UavSpec uav;
    SensingSpec sensing;
    std::vector<FaultSpec> faults;  // docs/faults.md; empty: no fault injection
};

// The outcome of reading a scenario: a scenario and its warnings, or one error message naming
// the source, the field and what was expected ("FILE: field `uav.start`: expected ...").
struct ScenarioLoad {
    std::optional<Scenario> scenario;
    std::string error;
    std::vector<std::string> warnings;  // each also names the source and the field
    bool ok() const { return scenario.has_value(); }
};

ScenarioLoad load_scenario_file(const std::string& path);
// `source` names the text in messages (usually the file's path).
ScenarioLoad parse_scenario(const std::string& json_text, const std::string& source);
// The checks that need the whole scenario (start inside an obstacle, target speeds); the
// parser runs them too. Returns the error ("" if none) and appends warnings.
std::string check_scenario(const Scenario& scenario, std::vector<std::string>& warnings);

// The paper's medium case: a random 140-obstacle forest in a 20 x 20 x 3 m arena, a random
// target at mean / max 1.5 / 2.9 m/s starting at the origin heading +x, 40 s, seed 1, the UAV
// 1.5 m behind it at the 1.5 m stand-off height.
Scenario default_scenario();

// What the simulator runs: the target's true motion and the world built around it.
struct ScenarioSetup {
    std::unique_ptr<TargetPath> target;
    World world;
};

// The target path first (random: seeded from the scenario's seed, started 1.5 m ahead (+x) of
// uav.start, rotated to head +x, regenerated until it stays 1 m inside the bounds), then the
// world: explicit obstacles plus, when asked for, a random forest kept clear of the target's
// path, the explicit obstacles and the UAV's start. Throws std::runtime_error if no random
// target path fits inside the bounds.
ScenarioSetup build_scenario(const Scenario& scenario);
std::unique_ptr<TargetPath> build_target_path(const Scenario& scenario);
World build_world(const Scenario& scenario, const TargetPath& target);

}  // namespace kestrel::sim
