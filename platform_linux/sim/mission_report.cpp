#include "platform_linux/sim/mission_report.hpp"

#include <iomanip>

#include "platform_linux/sim/fault_report.hpp"

namespace kestrel::sim {

namespace {

nlohmann::json stage_json(const StageStats& s) {
    return {{"median", s.median}, {"p99", s.p99}, {"max", s.max}};
}

}  // namespace

nlohmann::json mission_report_json(const MissionResult& r) {
    nlohmann::json states = nlohmann::json::object();
    for (const auto& [name, seconds] : r.state_seconds) states[name] = seconds;
    nlohmann::json tasks = nlohmann::json::array();
    std::uint64_t overruns = 0;
    std::uint64_t slips = 0;
    for (const TaskReport& t : r.tasks) {
        overruns += t.overruns;
        slips += t.slips;
        tasks.push_back({{"name", t.name},
                         {"runs", t.runs},
                         {"slips", t.slips},
                         {"overruns", t.overruns},
                         {"max_ms", t.max_ms},
                         {"mean_ms", t.mean_ms}});
    }
    nlohmann::json report = {
        {"name", r.name},
        {"seed", r.seed},
        {"duration_s", r.duration_s},
        {"takeoff_completed", r.takeoff_completed},
        {"tracking_rate", r.tracking_rate},
        {"collisions", r.collisions},
        {"min_clearance_m", r.min_clearance_m},
        {"min_target_distance_m", r.min_target_distance_m},
        {"target_visible_share", r.visible_share},
        {"states", states},
        {"work",
         {{"plans", r.plans},
          {"plans_committed", r.plans_committed},
          {"brakes", r.brakes},
          {"path_brakes", r.path_brakes},
          {"safety_violations", r.safety_violations},
          {"expansions_median", r.expansions_median},
          {"expansions_max", r.expansions_max},
          {"backend_iterations_max", r.backend_iterations_max},
          {"detections_used", r.detections_used},
          {"depth_frames", r.depth_frames},
          {"scheduler_slips", slips}}},
        // Wall-clock figures: they change from run to run and machine to machine.
        {"timing",
         {{"plan_ms", stage_json(r.total_ms)},
          {"predict_ms", stage_json(r.predict_ms)},
          {"front_ms", stage_json(r.front_ms)},
          {"back_ms", stage_json(r.back_ms)},
          {"overruns", overruns},
          {"tasks", tasks},
          {"wall_s", r.wall_s},
          {"speed_vs_real_time", r.wall_s > 0.0 ? r.duration_s / r.wall_s : 0.0}}},
    };
    if (!r.faults.faults.empty()) report["faults"] = fault_report_json(r.faults);
    return report;
}

void print_mission_summary(const MissionResult& r, std::ostream& out) {
    out << std::fixed << std::setprecision(3);
    out << "mission " << r.name << " (seed " << r.seed << "), " << r.duration_s << " s flown"
        << (r.takeoff_completed ? "" : " -- take-off did not complete") << "\n";
    out << "  tracking rate r_t      " << r.tracking_rate << "  (share of time < 3 m)\n";
    out << "  collisions             " << r.collisions << "\n";
    out << "  min clearance          " << r.min_clearance_m << " m\n";
    out << "  min target distance    " << r.min_target_distance_m << " m\n";
    out << "  target visible         " << r.visible_share << "\n";
    out << "  time per state        ";
    for (const auto& [name, seconds] : r.state_seconds)
        out << " " << name << " " << seconds << " s";
    out << "\n";
    out << "  planning ms (median / p99 / max): total " << r.total_ms.median << " / "
        << r.total_ms.p99 << " / " << r.total_ms.max << ", front " << r.front_ms.median << " / "
        << r.front_ms.p99 << ", back " << r.back_ms.median << " / " << r.back_ms.p99 << ", predict "
        << r.predict_ms.median << " / " << r.predict_ms.p99 << "\n";
    out << "  work: " << r.plans << " plans, " << r.plans_committed << " committed, " << r.brakes
        << " brakes (" << r.path_brakes << " along the path), " << r.safety_violations
        << " safety violations, expansions median " << r.expansions_median << " max "
        << r.expansions_max << ", back-end iterations max " << r.backend_iterations_max << "\n";
    out << "  tasks (runs / slips / overruns / max ms):";
    for (const TaskReport& t : r.tasks)
        out << " " << t.name << " " << t.runs << "/" << t.slips << "/" << t.overruns << "/"
            << t.max_ms;
    out << "\n";
    print_fault_summary(r.faults, out);
    out << "  simulated " << r.duration_s << " s in " << r.wall_s << " s wall ("
        << (r.wall_s > 0 ? r.duration_s / r.wall_s : 0.0) << "x real time)\n";
}

}  // namespace kestrel::sim
