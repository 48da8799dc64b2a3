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

// A runner at 3 m/s along a straight line in the open, the planner given the true future. A plan
// aimed at where the person is when it starts arrives about half a second later, so the gap
// settles near the stand-off plus that half second of running; aiming at where the person will
// be `tracker_goal_lead_s` later takes most of that back.
// The lead is measured with the whole-box target mask and the 0.9 / 0.8 m stand-off it was tuned
// with (session 16): under the boards' endpoint mask the unseen space just ahead of the person
// is not exempt, and aiming ahead closes nothing (docs/architecture.md, target mask).
double settled_gap_to_a_straight_runner(double goal_lead_s) {
    Params params = board_params();
    params.tracker_goal_lead_s = goal_lead_s;
    params.map_target_mask_endpoints = false;
    params.tracker_standoff_distance_m = 0.9;
    params.tracker_min_target_distance_m = 0.8;
    Scenario s;
    s.name = "straight-runner";
    s.duration_s = 26.0;
    s.world.bounds_min = Eigen::Vector3d(-20.0, -6.0, 0.0);
    s.world.bounds_max = Eigen::Vector3d(70.0, 6.0, 3.0);  // the runner ends at x = 66
    s.target.kind = TargetSpec::Kind::kWaypoints;
    // Standing for a second, then off at 3 m/s: evenly spaced waypoints give the spline that
    // speed between them; the last (where it stops) lies beyond the mission's end.
    s.target.waypoints.push_back(Waypoint{0.0, Eigen::Vector3d(-15.0, 0.0, 1.2)});
    for (int k = 0; k <= 27; ++k) {
        const double t = 1.0 + k;
        s.target.waypoints.push_back(Waypoint{t, Eigen::Vector3d(-15.0 + 3.0 * k, 0.0, 1.2)});
    }
    s.uav.start = Eigen::Vector3d(-16.5, 0.0, 1.5);
    s.sensing.ground_truth_prediction = true;
    MissionOptions options;
    options.measure_time = false;
    const MissionResult r = run_mission(s, params, options);
    EXPECT_EQ(r.collisions, 0);
    double sum = 0.0;
    int n = 0;
    for (const TraceSample& sample : r.trace.samples) {
        if (sample.t < 14.0 || sample.t > 24.0) continue;  // after closing in from the start
        sum += sample.horizontal_distance;
        ++n;
    }
    EXPECT_GT(n, 10);
    return n > 0 ? sum / n : 0.0;
}

// The boards leave the lead at 0: with Kestrel's own prediction aiming ahead costs more than it
// gains (docs/benchmarks.md); with an exact future and the box mask 0.25 s is the measured best.
TEST(MissionSlow, AimingAheadOfARunnerClosesTheGapThatAimingAtThemLeaves) {
    const double at_them = settled_gap_to_a_straight_runner(0.0);
    const double ahead = settled_gap_to_a_straight_runner(0.25);
    EXPECT_GT(at_them, 2.0);  // stand-off 0.9 m + about 0.45 s at 3 m/s
    EXPECT_LT(ahead, at_them - 0.4) << "aiming ahead " << ahead << " m, at them " << at_them;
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
