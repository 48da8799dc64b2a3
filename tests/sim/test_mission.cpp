// Closed-loop missions of the simulator: they fly, nothing collides, and a mission is the same
// every time outside its wall-clock figures (lockstep simulation).
#include <gtest/gtest.h>

#include "params/params.hpp"
#include "platform_linux/common/params_file.hpp"
#include "platform_linux/sim/mission.hpp"
#include "platform_linux/sim/mission_report.hpp"
#include "platform_linux/sim/target_motion.hpp"

namespace kestrel::sim {
namespace {

Params board_params() {
    Params params;
    std::string error;
    EXPECT_TRUE(platform::load_params_file(platform::board_params_path(), params, error)) << error;
    return params;
}

Scenario short_mission(int scenario_index, std::uint64_t seed, double seconds) {
    Scenario s = default_scenario();
    s.name = kTargetScenarios[scenario_index].name;
    s.seed = seed;
    s.duration_s = seconds;
    s.target.random.mean_speed = kTargetScenarios[scenario_index].mean_speed;
    s.target.random.max_speed = kTargetScenarios[scenario_index].max_speed;
    return s;
}

TEST(MissionSlow, EachScenarioClassTakesOffTracksAndNeverCollides) {
    const Params params = board_params();
    MissionOptions options;
    options.measure_time = false;
    for (int k = 0; k < 3; ++k) {
        const MissionResult r = run_mission(short_mission(k, 11 + k, 6.0), params, options);
        EXPECT_TRUE(r.takeoff_completed) << r.name;
        EXPECT_NEAR(r.duration_s, 6.0, 0.01) << r.name;
        EXPECT_EQ(r.collisions, 0) << r.name;
        EXPECT_GT(r.min_clearance_m, 0.0) << r.name;
        // The first seconds start 1.5 m behind the target: it is followed. The hard runner
        // (up to 3.9 m/s) currently gets away within them (issue #8 is open on r_t); this floor
        // guards against getting worse, it is not the target.
        const double floor = k < 2 ? 0.6 : 0.2;
        EXPECT_GT(r.tracking_rate, floor) << r.name << " r_t " << r.tracking_rate;
        EXPECT_GT(r.plans_committed, 50u) << r.name;
    }
}

TEST(MissionSlow, SameScenarioAndSeedGiveTheSameReportOutsideTiming) {
    const Params params = board_params();
    MissionOptions options;
    const Scenario scenario = short_mission(1, 5, 5.0);
    nlohmann::json a = mission_report_json(run_mission(scenario, params, options));
    nlohmann::json b = mission_report_json(run_mission(scenario, params, options));
    a.erase("timing");
    b.erase("timing");
    EXPECT_EQ(a.dump(), b.dump());
}

}  // namespace
}  // namespace kestrel::sim
