// kestrel_sim: flies one simulated mission and writes its report.
//
//   kestrel_sim [--scenario FILE] [--seed N] [--duration S] [--report DIR] [--params FILE]
//               [--ground-truth-prediction] [--quiet] [--log FILE [--log-budget-mb N]]
//
// Without arguments: the built-in default scenario (the paper's medium case). Exit codes: 0 when
// the mission ran (whatever its score), 2 for bad arguments, scenario or parameter files, 1 for
// other errors.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

#include "platform_linux/common/params_file.hpp"
#include "platform_linux/sim/mission.hpp"
#include "platform_linux/sim/mission_report.hpp"
#include "platform_linux/sim/report_html.hpp"
#include "platform_linux/sim/scenario.hpp"

namespace {

constexpr const char* kUsage =
    "usage: kestrel_sim [--scenario FILE] [--seed N] [--duration S] [--report DIR]\n"
    "                   [--params FILE] [--ground-truth-prediction] [--quiet]\n"
    "                   [--log FILE [--log-budget-mb N]]   (flight log, docs/flight_log.md)\n";

struct Args {
    std::string scenario;
    std::string report = "kestrel-report";
    std::string params;
    std::string log;
    double log_budget_mb = 0.0;  // 0: the flight log's default
    bool has_seed = false;
    std::uint64_t seed = 0;
    double duration = 0.0;
    bool ground_truth = false;
    bool quiet = false;
};

bool parse_args(int argc, char** argv, Args& args, std::string& error) {
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        const auto value = [&](const char* name) -> const char* {
            if (i + 1 >= argc) {
                error = std::string(name) + " needs a value";
                return nullptr;
            }
            return argv[++i];
        };
        const char* v = nullptr;
        if (a == "--scenario") {
            if (!(v = value("--scenario"))) return false;
            args.scenario = v;
        } else if (a == "--report") {
            if (!(v = value("--report"))) return false;
            args.report = v;
        } else if (a == "--params") {
            if (!(v = value("--params"))) return false;
            args.params = v;
        } else if (a == "--seed") {
            if (!(v = value("--seed"))) return false;
            char* end = nullptr;
            args.seed = std::strtoull(v, &end, 10);
            if (*v == '\0' || *end != '\0') {
                error = "--seed expects a non-negative integer, got `" + std::string(v) + "`";
                return false;
            }
            args.has_seed = true;
        } else if (a == "--duration") {
            if (!(v = value("--duration"))) return false;
            char* end = nullptr;
            args.duration = std::strtod(v, &end);
            if (*v == '\0' || *end != '\0' || !(args.duration > 0.0)) {
                error =
                    "--duration expects a positive number of seconds, got `" + std::string(v) + "`";
                return false;
            }
        } else if (a == "--log") {
            if (!(v = value("--log"))) return false;
            args.log = v;
        } else if (a == "--log-budget-mb") {
            if (!(v = value("--log-budget-mb"))) return false;
            char* end = nullptr;
            args.log_budget_mb = std::strtod(v, &end);
            if (*v == '\0' || *end != '\0' || !(args.log_budget_mb > 0.0)) {
                error = "--log-budget-mb expects a positive number, got `" + std::string(v) + "`";
                return false;
            }
        } else if (a == "--ground-truth-prediction") {
            args.ground_truth = true;
        } else if (a == "--quiet") {
            args.quiet = true;
        } else if (a == "--help" || a == "-h") {
            std::cout << kUsage;
            std::exit(0);
        } else {
            error = "unknown argument `" + a + "`";
            return false;
        }
    }
    return true;
}

}  // namespace

int main(int argc, char** argv) {
    using namespace kestrel;
    Args args;
    std::string error;
    if (!parse_args(argc, argv, args, error)) {
        std::cerr << "kestrel_sim: " << error << "\n" << kUsage;
        return 2;
    }
    sim::Scenario scenario = sim::default_scenario();
    if (!args.scenario.empty()) {
        const sim::ScenarioLoad load = sim::load_scenario_file(args.scenario);
        for (const std::string& w : load.warnings) std::cerr << "warning: " << w << "\n";
        if (!load.ok()) {
            std::cerr << "kestrel_sim: " << load.error << "\n";
            return 2;
        }
        scenario = *load.scenario;
        for (const std::string& w : sim::sim_ignored_fault_warnings(scenario.faults))
            std::cerr << "warning: " << args.scenario << ": " << w << "\n";
    }
    if (args.has_seed) scenario.seed = args.seed;
    if (args.duration > 0.0) scenario.duration_s = args.duration;

    Params params;
    const std::string params_path =
        args.params.empty() ? platform::board_params_path() : args.params;
    if (!platform::load_params_file(params_path, params, error)) {
        std::cerr << "kestrel_sim: " << error << "\n";
        return 2;
    }

    sim::MissionOptions options;
    options.ground_truth_prediction = args.ground_truth;
    options.log_path = args.log;
    options.log_budget_bytes = static_cast<std::uint64_t>(args.log_budget_mb * 1048576.0);
    const bool terminal = isatty(STDERR_FILENO) && !args.quiet;
    if (terminal) {
        options.progress = [](const sim::MissionProgress& p) {
            std::fprintf(stderr, "\r  t %5.1f / %.0f s   %-16s distance %5.2f m   ", p.t,
                         p.duration, p.state, p.distance);
            std::fflush(stderr);
        };
    }
    sim::MissionResult result;
    try {
        result = sim::run_mission(scenario, params, options);
    } catch (const std::exception& e) {
        std::cerr << "kestrel_sim: " << e.what() << "\n";
        return 1;
    }
    if (terminal) std::fprintf(stderr, "\n");
    sim::print_mission_summary(result, std::cout);

    const nlohmann::json report = sim::mission_report_json(result);
    std::error_code ec;
    std::filesystem::create_directories(args.report, ec);
    if (ec) {
        std::cerr << "kestrel_sim: cannot create " << args.report << ": " << ec.message() << "\n";
        return 1;
    }
    const std::filesystem::path dir(args.report);
    std::ofstream json_file(dir / "report.json");
    json_file << report.dump(2) << "\n";
    std::ofstream html_file(dir / "report.html");
    sim::write_report_html(result.trace, report, html_file);
    if (!json_file || !html_file) {
        std::cerr << "kestrel_sim: cannot write the report in " << args.report << "\n";
        return 1;
    }
    std::cout << "report: " << (dir / "report.json").string() << ", "
              << (dir / "report.html").string() << "\n";
    return 0;
}
