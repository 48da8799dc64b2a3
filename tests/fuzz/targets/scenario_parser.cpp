// Text -> the scenario parser; a scenario that parses is also built when that is bounded.
// Invariants: nothing escapes parse_scenario (every failure is an error message naming the
// source); exactly one of a scenario or an error comes back; warnings name the source; parsing
// is deterministic; a built scenario's target path is finite and its world has no more
// obstacles than asked for.
//
// Building is skipped (the harness's cap, not a parser rule) for random forests of more than
// kMaxForest obstacles, missions longer than kMaxDurationS and more than kMaxWaypoints
// waypoints: generation cost grows with them and is not what this target measures.
#include <cmath>
#include <exception>
#include <stdexcept>
#include <string>

#include "fuzz_targets.hpp"
#include "platform_linux/sim/scenario.hpp"

namespace kestrel::fuzz {
namespace {

constexpr const char* kScenarioTarget = "scenario_parser";
constexpr int kMaxForest = 20;
constexpr double kMaxDurationS = 15.0;
constexpr std::size_t kMaxWaypoints = 64;
const std::string kSource = "fuzz.json";

bool starts_with_source(const std::string& message) {
    return message.compare(0, kSource.size() + 2, kSource + ": ") == 0;
}

bool bounded_to_build(const sim::Scenario& s) {
    if (s.world.random_forest && s.world.random_forest->count > kMaxForest) return false;
    return s.duration_s <= kMaxDurationS && s.target.waypoints.size() <= kMaxWaypoints;
}

void check_setup(const sim::Scenario& scenario, const sim::ScenarioSetup& setup) {
    KESTREL_FUZZ_CHECK(kScenarioTarget, setup.target != nullptr);
    const std::size_t explicit_count = scenario.world.obstacles.size();
    const std::size_t forest_count =
        scenario.world.random_forest ? static_cast<std::size_t>(scenario.world.random_forest->count)
                                     : 0;
    KESTREL_FUZZ_CHECK(kScenarioTarget,
                       setup.world.obstacles().size() <= explicit_count + forest_count);
    constexpr int kSamples = 32;
    for (int i = 0; i <= kSamples; ++i) {
        const double t = scenario.duration_s * i / kSamples;
        KESTREL_FUZZ_CHECK(kScenarioTarget, setup.target->position(t).allFinite());
        KESTREL_FUZZ_CHECK(kScenarioTarget, setup.target->velocity(t).allFinite());
    }
}

void build_and_check(const sim::Scenario& scenario) {
    try {
        check_setup(scenario, sim::build_scenario(scenario));
    } catch (const std::runtime_error&) {
        // Documented: no random target path fits the bounds. A result, not a crash.
    }
}

}  // namespace

int fuzz_scenario_parser(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    sim::ScenarioLoad load;
    sim::ScenarioLoad again;
    try {
        load = sim::parse_scenario(text, kSource);
        again = sim::parse_scenario(text, kSource);
    } catch (const std::exception& e) {
        fuzz_invariant_failed(kScenarioTarget, e.what());
    } catch (...) {
        fuzz_invariant_failed(kScenarioTarget, "a non-standard exception escaped parse_scenario");
    }
    KESTREL_FUZZ_CHECK(kScenarioTarget, load.ok() == load.error.empty());
    KESTREL_FUZZ_CHECK(kScenarioTarget, load.ok() == again.ok() && load.error == again.error);
    KESTREL_FUZZ_CHECK(kScenarioTarget, load.warnings == again.warnings);
    for (const std::string& w : load.warnings)
        KESTREL_FUZZ_CHECK(kScenarioTarget, starts_with_source(w));
    if (!load.ok()) {
        KESTREL_FUZZ_CHECK(kScenarioTarget, starts_with_source(load.error));
        return 0;
    }
    const sim::Scenario& s = *load.scenario;
    KESTREL_FUZZ_CHECK(kScenarioTarget,
                       !s.name.empty() && std::isfinite(s.duration_s) && s.duration_s > 0);
    KESTREL_FUZZ_CHECK(kScenarioTarget,
                       (s.world.bounds_max.array() > s.world.bounds_min.array()).all());
    KESTREL_FUZZ_CHECK(kScenarioTarget, s.uav.start.allFinite());
    if (bounded_to_build(s)) {
        try {
            build_and_check(s);
        } catch (const std::exception& e) {
            fuzz_invariant_failed(kScenarioTarget, e.what());
        }
    }
    return 0;
}

}  // namespace kestrel::fuzz
