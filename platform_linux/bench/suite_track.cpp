// The `track` suite: Table II of the paper by closed-loop simulated missions. Mission k of a
// scenario is the default scenario (a fresh random 140-obstacle forest, the UAV 1.5 m behind the
// target at the stand-off height, the map sensed from empty) with the scenario's target speeds
// and its own seed. Every mission becomes one record; rows are computed from records only, so a
// run and a merge of its --missions-out files give the same rows.
#include "platform_linux/bench/suite_track.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <iterator>
#include <map>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

#include "bench_stats.hpp"
#include "platform_linux/common/params_file.hpp"
#include "platform_linux/sim/mission.hpp"
#include "platform_linux/sim/scenario.hpp"
#include "platform_linux/sim/target_motion.hpp"

namespace kestrel::bench {

namespace {

constexpr const auto& kScenarios = sim::kTargetScenarios;
constexpr double kPaperTrackingRate[kTrackScenarioCount] = {0.982, 0.914, 0.856};  // Table II
constexpr double kPaperTotalMs[kTrackScenarioCount] = {7.3, 13.8, 18.5};
constexpr double kUavMaxSpeed = 4.0;  // the paper does not state its own
constexpr double kUavMaxAccel = 5.0;
// One flown mission: what the rows need, and what a --missions-out line holds.
struct MissionRecord {
    int scenario = 0;  // index into kScenarios
    int mission = 0;
    std::uint64_t seed = 0;
    bool ground_truth = false;
    double duration_s = 0.0;  // requested
    double flown_s = 0.0;
    bool takeoff_completed = false;
    double tracking_rate = 0.0;
    int collisions = 0;
    double min_clearance_m = 0.0;
    double min_target_distance_m = 0.0;
    double visible_share = 0.0;
    std::uint64_t plans = 0, brakes = 0, path_brakes = 0, safety_violations = 0;
    double wall_s = 0.0;
    std::vector<std::int64_t> predict_us, front_us, back_us, total_us;  // per planning cycle
};

const char* protocol_name(bool ground_truth) {
    return ground_truth ? "ground_truth_prediction" : "closed_loop";
}

std::vector<double> to_ms(const std::vector<std::int64_t>& us) {
    std::vector<double> ms;
    ms.reserve(us.size());
    for (const std::int64_t v : us) ms.push_back(static_cast<double>(v) * 1e-3);
    return ms;
}

bool fail(std::string& error, std::string message) {
    error = std::move(message);
    return false;
}

sim::Scenario mission_scenario(const TrackOptions& o, int scenario, int mission) {
    sim::Scenario s = sim::default_scenario();  // forest, arena, start 1.5 m behind the target
    s.name = std::string("track-") + kScenarios[scenario].name;
    s.seed = track_mission_seed(scenario, mission);
    s.duration_s = o.duration_s;
    s.target.random.mean_speed = kScenarios[scenario].mean_speed;
    s.target.random.max_speed = kScenarios[scenario].max_speed;
    s.uav.v_max = kUavMaxSpeed;
    s.uav.a_max = kUavMaxAccel;
    s.sensing.ground_truth_prediction = o.ground_truth;
    return s;
}

MissionRecord fly(const TrackOptions& o, const Params& params, int scenario, int mission) {
    const sim::Scenario s = mission_scenario(o, scenario, mission);
    sim::MissionOptions options;
    options.ground_truth_prediction = o.ground_truth;
    const sim::MissionResult r = sim::run_mission(s, params, options);
    MissionRecord m;
    m.scenario = scenario;
    m.mission = mission;
    m.seed = r.seed;
    m.ground_truth = o.ground_truth;
    m.duration_s = o.duration_s;
    m.flown_s = r.duration_s;
    m.takeoff_completed = r.takeoff_completed;
    m.tracking_rate = r.tracking_rate;
    m.collisions = r.collisions;
    m.min_clearance_m = r.min_clearance_m;
    m.min_target_distance_m = r.min_target_distance_m;
    m.visible_share = r.visible_share;
    m.plans = r.plans;
    m.brakes = r.brakes;
    m.path_brakes = r.path_brakes;
    m.safety_violations = r.safety_violations;
    m.wall_s = r.wall_s;
    const auto us = [](double ms) { return static_cast<std::int64_t>(std::llround(ms * 1e3)); };
    for (const sim::PlanTiming& p : r.trace.plans) {
        m.predict_us.push_back(us(p.predict_ms));
        m.front_us.push_back(us(p.front_ms));
        m.back_us.push_back(us(p.back_ms));
        m.total_us.push_back(us(p.total_ms));
    }
    return m;
}

nlohmann::json record_json(const MissionRecord& m) {
    nlohmann::json j = {{"scenario", kScenarios[m.scenario].name},
                        {"mission", m.mission},
                        {"seed", m.seed},
                        {"protocol", protocol_name(m.ground_truth)},
                        {"duration_s", m.duration_s},
                        {"flown_s", m.flown_s},
                        {"takeoff_completed", m.takeoff_completed},
                        {"tracking_rate", m.tracking_rate},
                        {"collisions", m.collisions},
                        {"min_clearance_m", m.min_clearance_m},
                        {"min_target_distance_m", m.min_target_distance_m},
                        {"target_visible_share", m.visible_share},
                        {"plans", m.plans},
                        {"brakes", m.brakes},
                        {"path_brakes", m.path_brakes},
                        {"safety_violations", m.safety_violations},
                        {"wall_s", m.wall_s}};
    const std::pair<const char*, const std::vector<std::int64_t>*> stages[] = {
        {"front", &m.front_us}, {"back", &m.back_us}, {"total", &m.total_us}};
    for (const auto& [name, values] : stages) {
        j[std::string("t_") + name + "_ms_median"] = percentile(to_ms(*values), 0.5);
        j[std::string("t_") + name + "_ms_p99"] = percentile(to_ms(*values), 0.99);
    }
    j["cycles_us"] = {{"predict", m.predict_us},
                      {"front", m.front_us},
                      {"back", m.back_us},
                      {"total", m.total_us}};
    return j;
}

// Throws (nlohmann or std::runtime_error) on a malformed line.
MissionRecord record_from_json(const nlohmann::json& j) {
    MissionRecord m;
    const std::string scenario = j.at("scenario").get<std::string>();
    m.scenario = -1;
    for (int s = 0; s < kTrackScenarioCount; ++s)
        if (scenario == kScenarios[s].name) m.scenario = s;
    if (m.scenario < 0) throw std::runtime_error("unknown scenario `" + scenario + "`");
    m.mission = j.at("mission").get<int>();
    m.seed = j.at("seed").get<std::uint64_t>();
    if (m.mission < 0 || m.seed != track_mission_seed(m.scenario, m.mission))
        throw std::runtime_error("mission " + std::to_string(m.mission) + " has seed " +
                                 std::to_string(m.seed) + ", not this version's");
    const std::string protocol = j.at("protocol").get<std::string>();
    m.ground_truth = protocol == protocol_name(true);
    if (!m.ground_truth && protocol != protocol_name(false))
        throw std::runtime_error("unknown protocol `" + protocol + "`");
    m.duration_s = j.at("duration_s").get<double>();
    m.flown_s = j.at("flown_s").get<double>();
    m.takeoff_completed = j.at("takeoff_completed").get<bool>();
    m.tracking_rate = j.at("tracking_rate").get<double>();
    m.collisions = j.at("collisions").get<int>();
    m.min_clearance_m = j.at("min_clearance_m").get<double>();
    m.min_target_distance_m = j.at("min_target_distance_m").get<double>();
    m.visible_share = j.at("target_visible_share").get<double>();
    m.plans = j.at("plans").get<std::uint64_t>();
    m.brakes = j.at("brakes").get<std::uint64_t>();
    m.path_brakes = j.at("path_brakes").get<std::uint64_t>();
    m.safety_violations = j.at("safety_violations").get<std::uint64_t>();
    m.wall_s = j.at("wall_s").get<double>();
    const nlohmann::json& c = j.at("cycles_us");
    c.at("predict").get_to(m.predict_us);
    c.at("front").get_to(m.front_us);
    c.at("back").get_to(m.back_us);
    c.at("total").get_to(m.total_us);
    return m;
}

// Reads every file; fails on a malformed line, a mission seen twice or mixed protocols.
bool read_records(const std::vector<std::string>& files, std::vector<MissionRecord>& out,
                  std::string& error) {
    std::map<std::pair<int, int>, std::string> seen;  // (scenario, mission) -> where
    for (const std::string& file : files) {
        std::ifstream in(file);
        if (!in) return fail(error, "--merge: cannot read " + file);
        std::string line;
        for (int n = 1; std::getline(in, line); ++n) {
            if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
            const std::string where = file + ":" + std::to_string(n);
            MissionRecord m;
            try {
                m = record_from_json(nlohmann::json::parse(line));
            } catch (const std::exception& e) {
                return fail(error, where + ": not a track mission line: " + e.what());
            }
            if (!out.empty() &&
                (m.ground_truth != out[0].ground_truth || m.duration_s != out[0].duration_s))
                return fail(error,
                            where + ": protocol or duration differs from the first mission's");
            const auto [it, fresh] = seen.emplace(std::make_pair(m.scenario, m.mission), where);
            if (!fresh)
                return fail(error, where + ": mission " + std::to_string(m.mission) + " of " +
                                       kScenarios[m.scenario].name + " already read at " +
                                       it->second);
            out.push_back(std::move(m));
        }
    }
    if (out.empty()) return fail(error, "--merge: no missions in the given files");
    return true;
}

nlohmann::json scenario_row(int scenario, const std::vector<const MissionRecord*>& ms) {
    std::vector<double> rates, speeds;
    std::vector<std::int64_t> predict, front, back, total;
    int collisions = 0, collided = 0, takeoff_failures = 0;
    double min_clearance = ms[0]->min_clearance_m, min_distance = ms[0]->min_target_distance_m;
    double rate_sum = 0.0, wall = 0.0;
    std::uint64_t brakes = 0, path_brakes = 0, violations = 0;
    for (const MissionRecord* m : ms) {
        rates.push_back(m->tracking_rate);
        rate_sum += m->tracking_rate;
        collisions += m->collisions;
        collided += m->collisions > 0 ? 1 : 0;
        takeoff_failures += m->takeoff_completed ? 0 : 1;
        min_clearance = std::min(min_clearance, m->min_clearance_m);
        min_distance = std::min(min_distance, m->min_target_distance_m);
        brakes += m->brakes;
        path_brakes += m->path_brakes;
        violations += m->safety_violations;
        wall += m->wall_s;
        speeds.push_back(m->wall_s > 0.0 ? m->flown_s / m->wall_s : 0.0);
        predict.insert(predict.end(), m->predict_us.begin(), m->predict_us.end());
        front.insert(front.end(), m->front_us.begin(), m->front_us.end());
        back.insert(back.end(), m->back_us.begin(), m->back_us.end());
        total.insert(total.end(), m->total_us.begin(), m->total_us.end());
    }
    const std::vector<double> front_ms = to_ms(front), back_ms = to_ms(back);
    const std::vector<double> total_ms = to_ms(total);
    return {{"scenario", kScenarios[scenario].name},
            {"protocol", protocol_name(ms[0]->ground_truth)},
            {"target_mean_speed", kScenarios[scenario].mean_speed},
            {"target_max_speed", kScenarios[scenario].max_speed},
            {"duration_s", ms[0]->duration_s},
            {"missions", ms.size()},
            {"tracking_rate", rate_sum / static_cast<double>(ms.size())},
            {"tracking_rate_min", *std::min_element(rates.begin(), rates.end())},
            {"tracking_rate_median", percentile(rates, 0.5)},
            {"collisions", collisions},
            {"missions_with_collision", collided},
            {"takeoff_failures", takeoff_failures},
            {"min_clearance_m", min_clearance},
            {"min_target_distance_m", min_distance},
            {"planning_cycles", total.size()},
            {"brakes", brakes},
            {"path_brakes", path_brakes},
            {"safety_violations", violations},
            {"t_predict_ms_median", percentile(to_ms(predict), 0.5)},
            {"t_front_ms_median", percentile(front_ms, 0.5)},
            {"t_front_ms_p99", percentile(front_ms, 0.99)},
            {"t_back_ms_median", percentile(back_ms, 0.5)},
            {"t_back_ms_p99", percentile(back_ms, 0.99)},
            {"t_total_ms_median", percentile(total_ms, 0.5)},
            {"t_total_ms_p99", percentile(total_ms, 0.99)},
            {"sim_speed_x_real_time", percentile(speeds, 0.5)},
            {"wall_s", wall},
            {"paper_tracking_rate", kPaperTrackingRate[scenario]},
            {"paper_t_total_ms", kPaperTotalMs[scenario]}};
}

// One row per scenario that has missions, in kScenarios order, missions by index.
void rows_from_records(std::vector<MissionRecord> records, std::ostream& text,
                       nlohmann::json& rows) {
    std::sort(records.begin(), records.end(), [](const MissionRecord& a, const MissionRecord& b) {
        return std::make_pair(a.scenario, a.mission) < std::make_pair(b.scenario, b.mission);
    });
    text << std::left << std::setw(8) << "scenario" << std::right << std::setw(9) << "missions"
         << std::setw(8) << "r_t" << std::setw(7) << "paper" << std::setw(8) << "r_t min"
         << std::setw(6) << "coll" << std::setw(7) << "coll.m" << std::setw(8) << "clear"
         << std::setw(8) << "front" << std::setw(8) << "back" << std::setw(8) << "total"
         << std::setw(7) << "paper" << std::setw(9) << "tot p99" << std::setw(8) << "x real"
         << "\n";
    for (int s = 0; s < kTrackScenarioCount; ++s) {
        std::vector<const MissionRecord*> ms;
        for (const MissionRecord& m : records)
            if (m.scenario == s) ms.push_back(&m);
        if (ms.empty()) continue;
        const nlohmann::json row = scenario_row(s, ms);
        const auto num = [&](const char* key) { return row.at(key).get<double>(); };
        text << std::left << std::setw(8) << kScenarios[s].name << std::right << std::setw(9)
             << ms.size() << std::fixed << std::setprecision(1) << std::setw(7)
             << 100.0 * num("tracking_rate") << "%" << std::setw(6) << 100.0 * kPaperTrackingRate[s]
             << "%" << std::setw(7) << 100.0 * num("tracking_rate_min") << "%" << std::setw(6)
             << row.at("collisions").get<int>() << std::setw(7)
             << row.at("missions_with_collision").get<int>() << std::setprecision(2) << std::setw(8)
             << num("min_clearance_m") << std::setprecision(3) << std::setw(8)
             << num("t_front_ms_median") << std::setw(8) << num("t_back_ms_median") << std::setw(8)
             << num("t_total_ms_median") << std::setprecision(1) << std::setw(7) << kPaperTotalMs[s]
             << std::setprecision(3) << std::setw(9) << num("t_total_ms_p99")
             << std::setprecision(1) << std::setw(8) << num("sim_speed_x_real_time") << "\n";
        rows.push_back(row);
    }
    text << "  r_t: mean over missions (min: worst mission); coll.m: missions with a collision;"
            " clear: min clearance m;\n  times ms, medians / p99 over every planning cycle of"
            " every mission; paper: Table II\n";
    text.unsetf(std::ios::floatfield);
}

std::string clock_text(double seconds) {
    const long s = std::lround(std::max(0.0, seconds));
    return std::to_string(s / 60) + "m" + (s % 60 < 10 ? "0" : "") + std::to_string(s % 60) + "s";
}

// Flies the selected missions on `jobs` threads; records come back in (scenario, mission) order
// and are written to `out` (if open) in that order as soon as a prefix is complete.
bool fly_all(const TrackOptions& o, const Params& params, std::ofstream* out,
             std::vector<MissionRecord>& records, std::string& error) {
    std::vector<std::pair<int, int>> work;
    for (const int s : o.scenarios)
        for (int k = 0; k < o.missions; ++k)
            if (o.shard.contains(k)) work.emplace_back(s, k);
    records.assign(work.size(), MissionRecord{});
    std::vector<char> done(work.size(), 0);
    std::atomic<std::size_t> next{0};
    std::atomic<bool> failed{false};
    std::mutex lock;
    std::size_t finished = 0, written = 0;
    double rate_sum = 0.0;
    const bool terminal = isatty(STDERR_FILENO) != 0;
    const auto start = std::chrono::steady_clock::now();
    const auto worker = [&] {
        for (std::size_t i = next++; i < work.size() && !failed; i = next++) {
            MissionRecord m;
            try {
                m = fly(o, params, work[i].first, work[i].second);
            } catch (const std::exception& e) {
                const std::lock_guard<std::mutex> guard(lock);
                error = std::string("mission ") + std::to_string(work[i].second) + " of " +
                        kScenarios[work[i].first].name + ": " + e.what();
                failed = true;
                return;
            }
            const std::lock_guard<std::mutex> guard(lock);
            rate_sum += m.tracking_rate;
            records[i] = std::move(m);
            done[i] = 1;
            ++finished;
            for (; out != nullptr && written < work.size() && done[written]; ++written)
                *out << record_json(records[written]).dump() << "\n" << std::flush;
            if (terminal) {
                const double elapsed =
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
                const double left = elapsed / double(finished) * double(work.size() - finished);
                std::fprintf(stderr, "\r  track: %zu / %zu missions, running r_t %.3f, %s left   ",
                             finished, work.size(), rate_sum / double(finished),
                             clock_text(left).c_str());
                std::fflush(stderr);
            }
        }
    };
    std::vector<std::thread> threads;
    const std::size_t count = std::min<std::size_t>(std::size_t(o.jobs), work.size());
    for (std::size_t t = 1; t < count; ++t) threads.emplace_back(worker);
    worker();
    for (std::thread& t : threads) t.join();
    if (terminal && !work.empty()) std::fprintf(stderr, "\n");
    if (out != nullptr && !*out) return fail(error, "cannot write " + o.missions_out);
    return !failed;
}

}  // namespace

std::uint64_t track_mission_seed(int scenario_index, int mission) {
    return std::uint64_t(kTrackMaxMissions) * std::uint64_t(scenario_index + 1) +
           std::uint64_t(mission);
}

bool track_key_is_wall_clock(const std::string& key) {
    const bool timing = key.rfind("t_", 0) == 0 && key.find("_ms_") != std::string::npos;
    return timing || key == "wall_s" || key == "sim_speed_x_real_time" || key == "cycles_us";
}

int run_track_suite(const SuiteArgs& args, nlohmann::json& rows) {
    std::ostream& text = *args.text;
    TrackOptions o;
    std::string error;
    if (!parse_track_options(args, o, error)) {
        text << "track: " << error << "\n  " << kTrackFlags << "\n";
        return 2;
    }
    std::vector<MissionRecord> records;
    if (!o.merge.empty()) {
        if (!read_records(o.merge, records, error)) {
            text << "track: " << error << "\n";
            return 2;
        }
        text << "track: " << records.size() << " missions merged from " << o.merge.size()
             << " file(s), " << protocol_name(records[0].ground_truth) << ", "
             << records[0].duration_s << " s each\n";
        rows_from_records(std::move(records), text, rows);
        return 0;
    }
    Params params;
    const std::string params_path =
        o.params_path.empty() ? platform::board_params_path() : o.params_path;
    if (!platform::load_params_file(params_path, params, error)) {
        text << "track: " << error << "\n";
        return o.params_path.empty() ? 1 : 2;  // the board's own file, or the caller's
    }
    std::ofstream out;
    if (!o.missions_out.empty()) {
        out.open(o.missions_out, std::ios::trunc);
        if (!out) {
            text << "track: --missions-out: cannot write " << o.missions_out << "\n";
            return 2;
        }
    }
    text << "track: Table II, "
         << (o.ground_truth ? "ground-truth prediction (the paper's protocol)"
                            : "closed loop (Kestrel's prediction from noisy detections)")
         << "; " << o.missions << " missions x " << o.duration_s << " s per scenario";
    if (o.shard.count > 1) text << ", shard " << o.shard.index << "/" << o.shard.count;
    text << "; UAV v_max " << kUavMaxSpeed << " a_max " << kUavMaxAccel << "; " << o.jobs
         << " job(s); parameters " << params_path << "\n";
    if (!fly_all(o, params, out.is_open() ? &out : nullptr, records, error)) {
        text << "track: " << error << "\n";
        return 1;
    }
    if (records.empty()) {
        text << "track: this shard holds none of the " << o.missions << " missions\n";
        return 0;
    }
    rows_from_records(std::move(records), text, rows);
    return 0;
}

}  // namespace kestrel::bench
