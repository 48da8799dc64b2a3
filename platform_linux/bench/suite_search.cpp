// The `search` suite: the front-end of the paper's Table II. For each scenario, fresh seeded
// 140-obstacle worlds (fully known), a target path from the target motion generator, and a
// query every 0.05 s with the vehicle 1.5-3 m behind the target on its path, moving with it,
// given the target's true future. Obstacles are placed away from the target's path (at least
// 0.5 m from its footprint), which is a target that walks through free space.
// Front-end time = kinodynamic search + corridor, wall-clock; success = a complete (goal or
// horizon) search whose path is collision-free and within limits when re-checked densely, with
// a corridor that passes check_corridor.
#include "platform_linux/bench/suite_search.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "base/rng.hpp"
#include "bench_stats.hpp"
#include "corridor/corridor.hpp"
#include "corridor/corridor_check.hpp"
#include "map/rolling_map.hpp"
#include "params/params.hpp"
#include "platform_linux/sim/render_world.hpp"
#include "platform_linux/sim/target_motion.hpp"
#include "platform_linux/sim/world.hpp"
#include "search/grid_astar.hpp"
#include "search/kinodynamic_search.hpp"

namespace kestrel::bench {

namespace {

using Scenario = sim::TargetScenario;
constexpr const auto& kScenarios = sim::kTargetScenarios;

constexpr double kSearchMissionSeconds = 22.0;
constexpr double kQueryStep = 0.05;
constexpr double kTargetClearance = 0.5;  // obstacles keep this far from the target's path
constexpr double kArenaLimit = 9.0;       // the target path must stay inside +-this

// The target's true future as seen at `now`: linear interpolation of the motion samples.
class SampledFuture final : public search::TargetFuture {
  public:
    SampledFuture(const std::vector<sim::TargetSample>& samples, double now)
        : samples_(samples), now_(now) {}
    Eigen::Vector3d position_at(double tau) const override {
        return sample(tau, [](const sim::TargetSample& s) { return s.position; });
    }
    Eigen::Vector3d velocity_at(double tau) const override {
        return sample(tau, [](const sim::TargetSample& s) { return s.velocity; });
    }

  private:
    template <typename Get>
    Eigen::Vector3d sample(double tau, Get get) const {
        const double step = samples_[1].t - samples_[0].t;
        const double x = std::clamp((now_ + tau) / step, 0.0, double(samples_.size() - 1));
        const auto i = std::min(static_cast<std::size_t>(x), samples_.size() - 2);
        const double w = x - double(i);
        return (1.0 - w) * get(samples_[i]) + w * get(samples_[i + 1]);
    }
    const std::vector<sim::TargetSample>& samples_;
    double now_;
};

// Dense re-check of a search path: free at 5 ms steps, |v| and |a| within limits.
bool path_is_valid(const map::OccupancyQuery& map, const search::SearchResult& r,
                   const search::SearchConfig& config) {
    const double duration = r.path.duration();
    const int n = std::max(1, static_cast<int>(std::ceil(duration / 0.005)));
    const double v0 = r.path.segments.empty() ? 0.0 : r.path.segments[0].v0.norm();
    for (int i = 0; i <= n; ++i) {
        const double t = duration * i / n;
        if (!map.is_free(r.path.position(t))) return false;
        if (r.path.velocity(t).norm() > std::max(config.max_speed, v0) + 1e-9) return false;
        if (r.path.acceleration(t).norm() > config.max_accel + 1e-9) return false;
    }
    return true;
}

struct ScenarioStats {
    std::vector<double> front_ms, search_ms, corridor_ms, expansions, cubes;
    std::vector<double> front_ms_expanded;  // queries the root's analytic expansion did not end
    int queries = 0, success = 0, invalid_paths = 0, corridor_failures = 0;
    int status_count[7] = {0, 0, 0, 0, 0, 0, 0};
    double placed_sum = 0.0;
    int worlds = 0, regenerated_paths = 0;
};

using BenchSearch = search::KinodynamicSearch<20000, 20000>;
using BenchMap = map::RollingMap<256, 32, 1024>;

// Runs the queries of one scenario. When `collect` is given, every successful query also adds
// its corridor, start and end state there: the back-end benchmark optimizes those.
void run_scenario(const Scenario& scenario, int instances, BenchSearch& search,
                  corridor::Corridor<64>& corr, const corridor::CorridorConfig& corridor_config,
                  BenchMap& map, ScenarioStats& stats, BackendScenario* collect = nullptr) {
    using Clock = std::chrono::steady_clock;
    auto result = std::make_unique<search::SearchResult>();
    for (int instance = 0; instance < instances; ++instance) {
        sim::TargetMotionConfig motion;
        motion.mean_speed = scenario.mean_speed;
        motion.max_speed = scenario.max_speed;
        motion.arena_half_size = 6.5;
        std::vector<sim::TargetSample> samples;
        std::uint64_t seed = 5000 + static_cast<std::uint64_t>(instance);
        for (int attempt = 0;; ++attempt, seed += 100000) {
            samples = sim::TargetMotion::generate(motion, seed, kSearchMissionSeconds);
            bool inside = true;
            for (const auto& s : samples) {
                inside = inside && std::fabs(s.position.x()) < kArenaLimit &&
                         std::fabs(s.position.y()) < kArenaLimit;
            }
            if (inside) break;
            ++stats.regenerated_paths;
        }
        // Keep-out segments along the path every ~0.25 m, and the arc length for the lag.
        std::vector<sim::KeepOut> keep_out;
        std::vector<double> arc(samples.size(), 0.0);
        Eigen::Vector2d last = samples[0].position.head<2>();
        for (std::size_t i = 1; i < samples.size(); ++i) {
            arc[i] = arc[i - 1] + (samples[i].position - samples[i - 1].position).norm();
            const Eigen::Vector2d p = samples[i].position.head<2>();
            if ((p - last).norm() >= 0.25 || i + 1 == samples.size()) {
                keep_out.push_back({last, p, kTargetClearance});
                last = p;
            }
        }
        sim::WorldConfig world_config;
        world_config.start = samples[0].position.head<2>();
        const sim::World world = sim::World::generate(world_config, seed * 7 + 3, keep_out);
        // The planner works on the world rendered into the occupancy map, fully known; paths
        // and corridors are then checked against the exact world.
        const Eigen::Vector3d middle(0.0, 0.0, 1.0);
        // The map inflates by the vehicle radius, measured between voxel centres, so the
        // clearance it guarantees from the true surfaces is that radius less half a voxel
        // diagonal; paths and corridors are checked against the exact world with that clearance.
        map::MapConfig map_config;
        map_config.inflation_radius = world_config.inflation;
        sim::WorldConfig check_config = world_config;
        check_config.inflation =
            world_config.inflation - 0.5 * std::sqrt(3.0) * map_config.resolution;
        const sim::World truth(check_config, world.obstacles());
        // Fully known inside the arena; outside it nothing is known, and nothing is free.
        map_config.unknown_policy = map::UnknownPolicy::kOccupied;
        map_config.ceiling_enabled = true;  // the world has a ceiling; the map must know it
        map_config.ceiling_z = world_config.bounds_max.z();
        if (map.init(map_config, middle) != Status::kOk) return;
        const Eigen::AlignedBox3d arena(world_config.bounds_min, world_config.bounds_max);
        sim::render_world(world, arena, map);
        stats.placed_sum += world.placed();
        ++stats.worlds;

        Rng rng(seed * 13 + 1);
        const double step = samples[1].t - samples[0].t;
        for (double now = 1.0; now <= kSearchMissionSeconds - 3.0; now += kQueryStep) {
            const auto k = static_cast<std::size_t>(std::llround(now / step));
            const double lag = rng.uniform(1.5, 3.0);
            if (arc[k] < lag) continue;
            std::size_t j = k;
            while (j > 0 && arc[k] - arc[j] < lag) --j;
            search::KinoState start;
            start.position = samples[j].position;
            start.velocity = samples[j].velocity;
            const SampledFuture future(samples, now);

            map.set_vehicle_position(start.position);
            const auto t0 = Clock::now();
            search.plan(map, start, future, *result);
            const auto t1 = Clock::now();
            bool corridor_ok = false;
            if (search::is_complete(result->status)) {
                corridor_ok =
                    corr.build(map, result->path, corridor_config) == corridor::CorridorStatus::kOk;
            }
            const auto t2 = Clock::now();
            ++stats.queries;
            ++stats.status_count[static_cast<int>(result->status)];
            stats.search_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
            stats.corridor_ms.push_back(std::chrono::duration<double, std::milli>(t2 - t1).count());
            stats.front_ms.push_back(std::chrono::duration<double, std::milli>(t2 - t0).count());
            stats.expansions.push_back(result->counters.expansions);
            if (result->counters.expansions > 0) {
                stats.front_ms_expanded.push_back(
                    std::chrono::duration<double, std::milli>(t2 - t0).count());
            }
            if (!search::is_complete(result->status)) continue;
            const bool valid = path_is_valid(truth, *result, search.config());
            if (!valid) ++stats.invalid_paths;
            if (corridor_ok) {
                const corridor::CorridorCheck check =
                    corridor::check_corridor(truth, result->path, corr.cubes, corr.meetings, 0.01);
                corridor_ok = check.ok();
            }
            if (!corridor_ok) {
                ++stats.corridor_failures;
            }
            if (corridor_ok) stats.cubes.push_back(double(corr.cubes.size()));
            if (valid && corridor_ok) ++stats.success;
            if (valid && corridor_ok && collect != nullptr) {
                BackendCase c;
                c.corridor.assign(corr.cubes.begin(), corr.cubes.end());
                c.start = {start.position, start.velocity, Eigen::Vector3d::Zero()};
                c.end = {result->end_state.position, result->end_state.velocity,
                         Eigen::Vector3d::Zero()};
                collect->cases.push_back(std::move(c));
            }
        }
    }
}

template <std::size_t Nodes, std::size_t Open, std::size_t Cubes>
void memory_row(const char* board, std::ostream& text, nlohmann::json& rows) {
    const std::size_t search_bytes = sizeof(search::KinodynamicSearch<Nodes, Open>);
    const std::size_t grid_bytes = sizeof(search::GridAStar<Nodes>);
    const std::size_t corridor_bytes = sizeof(corridor::Corridor<Cubes>);
    const std::size_t result_bytes = sizeof(search::SearchResult);
    text << std::left << std::setw(16) << board << std::right << std::setw(8) << Nodes
         << std::setw(8) << Open << std::setw(7) << Cubes << std::setw(14) << search_bytes
         << std::setw(12) << grid_bytes << std::setw(12) << corridor_bytes << std::setw(12)
         << result_bytes << "\n";
    rows.push_back({{"scenario", std::string("memory_") + board},
                    {"board", board},
                    {"node_pool", Nodes},
                    {"open_list", Open},
                    {"corridor_cubes", Cubes},
                    {"kinodynamic_search_bytes", search_bytes},
                    {"grid_astar_bytes", grid_bytes},
                    {"corridor_bytes", corridor_bytes},
                    {"search_result_bytes", result_bytes}});
}

}  // namespace

BackendScenario search_backend_scenario(const std::string& scenario_name, int instances,
                                        std::size_t max_cases) {
    BackendScenario out;
    out.name = "search_" + scenario_name;
    const Params params;
    auto search = std::make_unique<BenchSearch>();
    auto corr = std::make_unique<corridor::Corridor<64>>();
    if (search->configure(search::SearchConfig::from_params(params)) != Status::kOk) return out;
    for (const Scenario& scenario : kScenarios) {
        if (scenario_name != scenario.name) continue;
        ScenarioStats stats;
        auto map = std::make_unique<BenchMap>();
        run_scenario(scenario, instances, *search, *corr,
                     corridor::CorridorConfig::from_params(params), *map, stats, &out);
    }
    // An even, deterministic subsample keeps the benchmark's size bounded.
    if (out.cases.size() > max_cases) {
        std::vector<BackendCase> kept;
        for (std::size_t k = 0; k < max_cases; ++k) {
            kept.push_back(out.cases[k * out.cases.size() / max_cases]);
        }
        out.cases = std::move(kept);
    }
    return out;
}

int run_search_suite(const SuiteArgs& args, nlohmann::json& rows) {
    int instances = 20;
    for (std::size_t i = 0; i < args.extra.size(); ++i) {
        const std::string& flag = args.extra[i];
        if (flag == "--quick") {
            instances = 3;
        } else if (flag == "--instances" && i + 1 < args.extra.size()) {
            instances = std::max(1, std::stoi(args.extra[++i]));
        } else {
            *args.text << "search: unknown flag " << flag << " (flags: --quick, --instances N)\n";
            return 2;
        }
    }
    std::ostream& text = *args.text;
    const Params params;  // the schema defaults (the boards' files do not override search yet)
    const search::SearchConfig config = search::SearchConfig::from_params(params);
    const corridor::CorridorConfig corridor_config = corridor::CorridorConfig::from_params(params);
    auto search = std::make_unique<BenchSearch>();
    auto corr = std::make_unique<corridor::Corridor<64>>();
    auto map = std::make_unique<BenchMap>();
    if (search->configure(config) != Status::kOk) {
        text << "search: invalid search configuration\n";
        return 1;
    }
    text << "search: " << instances << " worlds x " << kSearchMissionSeconds
         << " s per scenario, a query every " << kQueryStep << " s; v_max " << config.max_speed
         << " a_max " << config.max_accel << " budget " << config.max_expansions
         << " expansions, pool 20000\n";
    text << std::left << std::setw(8) << "scenario" << std::right << std::setw(8) << "queries"
         << std::setw(10) << "front med" << std::setw(10) << "front p99" << std::setw(10)
         << "front max" << std::setw(9) << "exp med" << std::setw(9) << "exp max" << std::setw(9)
         << "success" << std::setw(7) << "goal" << std::setw(7) << "horiz" << std::setw(7)
         << "budget" << std::setw(7) << "bad" << std::setw(7) << "corr!" << std::setw(8) << "placed"
         << "   (times ms)\n";
    for (const Scenario& scenario : kScenarios) {
        ScenarioStats s;
        run_scenario(scenario, instances, *search, *corr, corridor_config, *map, s);
        const double q = std::max(1, s.queries);
        const double exp_max = s.expansions.empty()
                                   ? 0.0
                                   : *std::max_element(s.expansions.begin(), s.expansions.end());
        const double front_max =
            s.front_ms.empty() ? 0.0 : *std::max_element(s.front_ms.begin(), s.front_ms.end());
        text << std::left << std::setw(8) << scenario.name << std::right << std::setw(8)
             << s.queries << std::fixed << std::setprecision(3) << std::setw(10)
             << percentile(s.front_ms, 0.5) << std::setw(10) << percentile(s.front_ms, 0.99)
             << std::setw(10) << front_max << std::setprecision(0) << std::setw(9)
             << percentile(s.expansions, 0.5) << std::setw(9) << exp_max << std::setprecision(3)
             << std::setw(9) << s.success / q << std::setw(7)
             << s.status_count[int(search::SearchStatus::kReachedGoal)] / q << std::setw(7)
             << s.status_count[int(search::SearchStatus::kReachedHorizon)] / q << std::setw(7)
             << s.status_count[int(search::SearchStatus::kBudgetExhausted)] / q << std::setw(7)
             << s.invalid_paths << std::setw(7) << s.corridor_failures << std::setprecision(1)
             << std::setw(8) << s.placed_sum / std::max(1, s.worlds) << "\n";
        text << "         search med/p99 " << std::setprecision(3) << percentile(s.search_ms, 0.5)
             << "/" << percentile(s.search_ms, 0.99) << " ms, corridor med/p99 "
             << percentile(s.corridor_ms, 0.5) << "/" << percentile(s.corridor_ms, 0.99)
             << " ms, cubes median " << percentile(s.cubes, 0.5)
             << "; queries that expanded: " << s.front_ms_expanded.size() << ", front med/p99 "
             << percentile(s.front_ms_expanded, 0.5) << "/" << percentile(s.front_ms_expanded, 0.99)
             << " ms\n";
        nlohmann::json row = {{"scenario", scenario.name},
                              {"target_mean_speed", scenario.mean_speed},
                              {"target_max_speed", scenario.max_speed},
                              {"queries", s.queries},
                              {"front_ms_median", percentile(s.front_ms, 0.5)},
                              {"front_ms_p99", percentile(s.front_ms, 0.99)},
                              {"front_ms_max", front_max},
                              {"expanded_queries", s.front_ms_expanded.size()},
                              {"front_ms_median_expanded", percentile(s.front_ms_expanded, 0.5)},
                              {"front_ms_p99_expanded", percentile(s.front_ms_expanded, 0.99)},
                              {"search_ms_median", percentile(s.search_ms, 0.5)},
                              {"search_ms_p99", percentile(s.search_ms, 0.99)},
                              {"corridor_ms_median", percentile(s.corridor_ms, 0.5)},
                              {"corridor_ms_p99", percentile(s.corridor_ms, 0.99)},
                              {"expansions_median", percentile(s.expansions, 0.5)},
                              {"expansions_max", exp_max},
                              {"success_rate", s.success / q},
                              {"invalid_paths", s.invalid_paths},
                              {"corridor_failures", s.corridor_failures},
                              {"cubes_median", percentile(s.cubes, 0.5)},
                              {"obstacles_placed_mean", s.placed_sum / std::max(1, s.worlds)},
                              {"target_paths_regenerated", s.regenerated_paths}};
        for (int k = 0; k < 7; ++k) {
            row[std::string("status_") + search::to_string(search::SearchStatus(k))] =
                s.status_count[k] / q;
        }
        rows.push_back(row);
    }
    text << "memory (bytes, sizeof):\n"
         << std::left << std::setw(16) << "board" << std::right << std::setw(8) << "nodes"
         << std::setw(8) << "open" << std::setw(7) << "cubes" << std::setw(14) << "kino search"
         << std::setw(12) << "grid A*" << std::setw(12) << "corridor" << std::setw(12) << "result"
         << "\n";
    memory_row<20000, 20000, 64>("sitl_x86_64", text, rows);
    memory_row<20000, 20000, 64>("jetson_orin_nx", text, rows);
    memory_row<8000, 8000, 32>("rpi4", text, rows);
    return 0;
}

}  // namespace kestrel::bench
