// The `backend` suite: wall-clock time, work counters and validation share of the back-end, and
// how far its fixed budget stops from convergence (final cost against a 10x budget run).
#include "platform_linux/bench/suite_backend.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <map>
#include <memory>

#include "backend/trajectory_optimizer.hpp"
#include "base/rng.hpp"
#include "base/static_vector.hpp"
#include "board_config.hpp"
#include "map/occupancy_query.hpp"
#include "params/params.hpp"
#include "platform_linux/bench/suite_search.hpp"

namespace kestrel::bench {

namespace {

using Optimizer = backend::TrajectoryOptimizer<board::kTrajectoryPieces, board::kLbfgsDimension,
                                               board::kLbfgsHistory>;
using Corridor = StaticVector<Eigen::AlignedBox3d, board::kCorridorCubes>;

// Free exactly inside the corridor union (what a corridor generator guarantees at best).
class CorridorWorld final : public map::OccupancyQuery {
  public:
    explicit CorridorWorld(const std::vector<Eigen::AlignedBox3d>& boxes) : boxes_(boxes) {}
    double resolution() const override { return 0.1; }
    Eigen::AlignedBox3d bounds() const override {
        Eigen::AlignedBox3d all;
        for (const auto& b : boxes_) all.extend(b);
        return all;
    }
    bool is_free(const Eigen::Vector3d& p) const override {
        for (const auto& b : boxes_) {
            if (b.contains(p)) return true;
        }
        return false;
    }
    bool is_box_free(const Eigen::AlignedBox3d& box) const override {
        for (const auto& b : boxes_) {
            if (b.contains(box)) return true;
        }
        return false;
    }

  private:
    const std::vector<Eigen::AlignedBox3d>& boxes_;
};

double quantile(std::vector<double> v, double q) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    const double pos = q * static_cast<double>(v.size() - 1);
    const std::size_t i = static_cast<std::size_t>(pos);
    const std::size_t j = std::min(i + 1, v.size() - 1);
    return v[i] + (pos - static_cast<double>(i)) * (v[j] - v[i]);
}

double mean(const std::vector<double>& v) {
    double s = 0.0;
    for (double x : v) s += x;
    return v.empty() ? 0.0 : s / static_cast<double>(v.size());
}

}  // namespace

BackendScenario synthetic_backend_scenario(const std::string& name, std::uint64_t seed,
                                           int case_count, int min_cubes, int max_cubes) {
    BackendScenario scenario;
    scenario.name = name;
    Rng rng(seed);
    for (int c = 0; c < case_count; ++c) {
        BackendCase k;
        const int cubes =
            min_cubes +
            static_cast<int>(rng.below(static_cast<std::uint64_t>(max_cubes - min_cubes + 1)));
        Eigen::Vector3d point(0.0, 0.0, 1.5);
        double heading = rng.uniform(-3.14159, 3.14159);
        Eigen::Vector3d first_dir = Eigen::Vector3d::UnitX();
        Eigen::Vector3d last_dir = Eigen::Vector3d::UnitX();
        k.start.p = point;
        for (int i = 0; i < cubes; ++i) {
            heading += rng.uniform(-1.2, 1.2);
            const Eigen::Vector3d dir =
                Eigen::Vector3d(std::cos(heading), std::sin(heading), rng.uniform(-0.3, 0.3))
                    .normalized();
            const Eigen::Vector3d next = point + rng.uniform(0.5, 2.5) * dir;
            Eigen::Vector3d grow(rng.uniform(0.25, 1.0), rng.uniform(0.25, 1.0),
                                 rng.uniform(0.25, 0.6));
            for (int d = 0; d < 3; ++d) {  // sides of at most ~3 m
                grow(d) =
                    std::min(grow(d), std::max(0.25, 0.5 * (3.0 - std::abs(next(d) - point(d)))));
            }
            k.corridor.emplace_back(point.cwiseMin(next) - grow, point.cwiseMax(next) + grow);
            if (i == 0) first_dir = dir;
            last_dir = dir;
            point = next;
        }
        k.end.p = point;
        k.start.v = rng.uniform(1.0, 3.0) * first_dir;
        k.end.v = rng.uniform(0.0, 2.0) * last_dir;
        scenario.cases.push_back(k);
    }
    return scenario;
}

nlohmann::json evaluate_backend_scenario(const BackendScenario& scenario,
                                         const backend::BackendConfig& config, int repetitions) {
    static std::unique_ptr<Optimizer> optimizer = std::make_unique<Optimizer>();
    static std::unique_ptr<Optimizer::Trajectory> out = std::make_unique<Optimizer::Trajectory>();
    backend::BackendConfig converged = config;
    converged.max_iterations *= 10;
    converged.max_evaluations *= 10;

    std::vector<double> times_ms, iterations, evaluations, splits, pieces, gaps, cubes, peak_speed,
        mean_speed;
    int validated = 0, validated_10x = 0, exhausted = 0, bad_input = 0, recovered = 0,
        recovery_tried = 0;
    std::map<std::string, int> failures;
    for (const BackendCase& k : scenario.cases) {
        Corridor corridor;
        for (const auto& b : k.corridor) (void)corridor.push_back(b);
        const CorridorWorld world(k.corridor);
        backend::BackendResult r;
        double best_ms = 1e300;
        std::vector<double> rep_ms;
        for (int rep = 0; rep < std::max(1, repetitions); ++rep) {
            const auto t0 = std::chrono::steady_clock::now();
            r = optimizer->optimize(config, world, corridor, k.start, k.end, *out);
            const auto t1 = std::chrono::steady_clock::now();
            rep_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
            best_ms = std::min(best_ms, rep_ms.back());
        }
        times_ms.push_back(quantile(rep_ms, 0.5));
        cubes.push_back(static_cast<double>(k.corridor.size()));
        iterations.push_back(r.iterations);
        evaluations.push_back(r.evaluations);
        splits.push_back(r.split_rounds);
        pieces.push_back(r.pieces);
        if (r.budget_exhausted) ++exhausted;
        if (r.recovery_attempts > 0) {
            ++recovery_tried;
            if (r.ok()) ++recovered;
        }
        if (r.status == backend::BackendStatus::kValidated) {
            peak_speed.push_back(r.max_speed);
            mean_speed.push_back(r.duration_s > 0.0 ? (k.end.p - k.start.p).norm() / r.duration_s
                                                    : 0.0);
        }
        if (r.status == backend::BackendStatus::kValidated) {
            ++validated;
        } else if (r.status == backend::BackendStatus::kBadInput) {
            ++bad_input;
            ++failures[std::string("bad input: ") + backend::to_string(r.bad_input)];
        } else if (r.status == backend::BackendStatus::kValidationFailed) {
            ++failures[backend::to_string(r.failure)];
        } else {
            ++failures[backend::to_string(r.status)];
        }
        const backend::BackendResult full =
            optimizer->optimize(converged, world, corridor, k.start, k.end, *out);
        if (full.status == backend::BackendStatus::kValidated) ++validated_10x;
        if (r.status != backend::BackendStatus::kBadInput && full.pieces == r.pieces) {
            gaps.push_back((r.cost - full.cost) / std::max(1.0, std::abs(full.cost)));
        }
    }
    const double n = static_cast<double>(scenario.cases.size());
    nlohmann::json row = {
        {"scenario", scenario.name},
        {"cases", scenario.cases.size()},
        {"cubes_mean", mean(cubes)},
        {"back_ms_median", quantile(times_ms, 0.5)},
        {"back_ms_p99", quantile(times_ms, 0.99)},
        {"back_ms_max",
         times_ms.empty() ? 0.0 : *std::max_element(times_ms.begin(), times_ms.end())},
        {"iterations_median", quantile(iterations, 0.5)},
        {"iterations_max",
         iterations.empty() ? 0.0 : *std::max_element(iterations.begin(), iterations.end())},
        {"evaluations_median", quantile(evaluations, 0.5)},
        {"evaluations_p99", quantile(evaluations, 0.99)},
        {"evaluations_max",
         evaluations.empty() ? 0.0 : *std::max_element(evaluations.begin(), evaluations.end())},
        {"split_rounds_mean", mean(splits)},
        {"pieces_max", pieces.empty() ? 0.0 : *std::max_element(pieces.begin(), pieces.end())},
        {"peak_speed_mean", mean(peak_speed)},
        {"displacement_per_second_mean", mean(mean_speed)},
        {"validated_rate", n > 0 ? validated / n : 0.0},
        {"validated_rate_10x_budget", n > 0 ? validated_10x / n : 0.0},
        {"budget_exhausted_rate", n > 0 ? exhausted / n : 0.0},
        {"recovery_tried_rate", n > 0 ? recovery_tried / n : 0.0},
        {"recovered_rate", n > 0 ? recovered / n : 0.0},
        {"bad_input", bad_input},
        {"cost_gap_vs_10x_median", quantile(gaps, 0.5)},
        {"cost_gap_vs_10x_p90", quantile(gaps, 0.9)},
        {"cost_gap_cases", gaps.size()},
        {"failures", failures},
    };
    return row;
}

int run_backend_suite(const SuiteArgs& args, nlohmann::json& rows) {
    bool quick = false;
    Params params;
    for (const std::string& flag : args.extra) {
        if (flag == "--quick") {
            quick = true;
            continue;
        }
        // --param=NAME=VALUE overrides one run-time parameter (for tuning runs).
        const std::string prefix = "--param=";
        const std::size_t eq = flag.find('=', prefix.size());
        if (flag.rfind(prefix, 0) == 0 && eq != std::string::npos) {
            const std::string line =
                flag.substr(prefix.size(), eq - prefix.size()) + " " + flag.substr(eq + 1) + "\n";
            ParamParseError error;
            if (parse_params(line.c_str(), line.size(), params, error) != Status::kOk) {
                *args.text << "backend: bad " << flag << ": " << error.reason << "\n";
                return 2;
            }
            continue;
        }
        *args.text << "backend: unknown flag " << flag << " (flags: --quick, --param=NAME=VALUE)\n";
        return 2;
    }
    std::ostream& text = *args.text;
    const backend::BackendConfig config = backend::BackendConfig::from_params(params);
    const int cases = quick ? 40 : 400;
    const int repetitions = quick ? 1 : 3;
    text << "backend: synthetic corridors, and the front end's corridors on the search "
            "benchmark's queries; "
         << cases << " cases per scenario, median of " << repetitions
         << " timed runs per case; v_max " << config.max_speed << " m/s, a_max " << config.max_accel
         << " m/s^2, budget " << config.max_iterations << " iterations / " << config.max_evaluations
         << " evaluations per round, " << config.split_rounds << " split rounds, "
         << config.recovery_attempts << " recovery attempts (penalty gain "
         << config.recovery_penalty_gain << ")\n";
    text << std::left << std::setw(22) << "scenario" << std::right << std::setw(9) << "ms med"
         << std::setw(9) << "ms p99" << std::setw(9) << "ms max" << std::setw(9) << "it med"
         << std::setw(8) << "it max" << std::setw(9) << "ev max" << std::setw(8) << "splits"
         << std::setw(8) << "valid" << std::setw(9) << "val 10x" << std::setw(9) << "budget"
         << std::setw(10) << "gap med" << std::setw(10) << "gap p90"
         << "\n";
    const struct {
        const char* name;
        int lo, hi;
        std::uint64_t seed;
    } synthetic[] = {{"synthetic_3to4_cubes", 3, 4, 101},
                     {"synthetic_5to6_cubes", 5, 6, 202},
                     {"synthetic_7to8_cubes", 7, 8, 303}};
    std::vector<BackendScenario> scenarios;
    for (const auto& s : synthetic) {
        scenarios.push_back(synthetic_backend_scenario(s.name, s.seed, cases, s.lo, s.hi));
    }
    // The corridors the front end produces on the search benchmark's queries (Table II).
    for (const char* name : {"simple", "medium", "hard"}) {
        scenarios.push_back(
            search_backend_scenario(name, quick ? 2 : 6, static_cast<std::size_t>(cases)));
    }
    for (const BackendScenario& scenario : scenarios) {
        nlohmann::json row = evaluate_backend_scenario(scenario, config, repetitions);
        text << std::left << std::setw(22) << scenario.name << std::right << std::fixed
             << std::setprecision(3) << std::setw(9) << row["back_ms_median"].get<double>()
             << std::setw(9) << row["back_ms_p99"].get<double>() << std::setw(9)
             << row["back_ms_max"].get<double>() << std::setprecision(0) << std::setw(9)
             << row["iterations_median"].get<double>() << std::setw(8)
             << row["iterations_max"].get<double>() << std::setw(9)
             << row["evaluations_max"].get<double>() << std::setprecision(2) << std::setw(8)
             << row["split_rounds_mean"].get<double>() << std::setprecision(3) << std::setw(8)
             << row["validated_rate"].get<double>() << std::setw(9)
             << row["validated_rate_10x_budget"].get<double>() << std::setw(9)
             << row["budget_exhausted_rate"].get<double>() << std::setprecision(4) << std::setw(10)
             << row["cost_gap_vs_10x_median"].get<double>() << std::setw(10)
             << row["cost_gap_vs_10x_p90"].get<double>() << "\n";
        text << "  peak speed mean " << std::setprecision(2) << row["peak_speed_mean"].get<double>()
             << " m/s, start-to-end displacement / duration "
             << row["displacement_per_second_mean"].get<double>() << " m/s; evaluations median "
             << std::setprecision(0) << row["evaluations_median"].get<double>() << " p99 "
             << row["evaluations_p99"].get<double>() << "; recovery tried / validated "
             << std::setprecision(3) << row["recovery_tried_rate"].get<double>() << " / "
             << row["recovered_rate"].get<double>() << "\n";
        if (!row["failures"].empty()) text << "  failures: " << row["failures"].dump() << "\n";
        rows.push_back(row);
    }
    return 0;
}

}  // namespace kestrel::bench
