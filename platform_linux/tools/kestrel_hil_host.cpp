// kestrel_hil_host: the host side of hardware-in-the-loop (docs/hil.md). Runs the simulator and
// presents its autopilot as a PX4 flight controller speaking MAVLink 2 on a pseudo-terminal;
// simulated detections, depth frames and the lockstep clock go to kestrel_flight over the HIL
// socket. Exit code: 0 mission flown, 1 mission failed, 2 bad arguments or set-up.
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>

#include "platform_linux/common/params_file.hpp"
#include "platform_linux/hil/hil_host.hpp"

namespace {

void usage() {
    std::cerr << "usage: kestrel_hil_host --hil-socket PATH [--link PATH] [--scenario FILE]\n"
                 "         [--duration S] [--params FILE] [--flight-params FILE]\n"
                 "         [--summary FILE] [--realtime] [--no-depth]\n"
                 "         [--connect-timeout S] [--step-timeout S] [--quiet]\n"
                 "  --link PATH           symlink to the pty (else only its path is printed)\n"
                 "  --scenario FILE       scenario JSON (docs/scenarios.md); default: the\n"
                 "                        built-in default scenario\n"
                 "  --duration S          mission time after take-off (overrides the scenario)\n"
                 "  --params FILE         parameters for the simulator (board defaults)\n"
                 "  --flight-params FILE  write the scenario's limits / fence for kestrel_flight\n"
                 "  --summary FILE        JSON summary\n"
                 "  --realtime            pace steps on the wall clock, count late ACKs\n";
}

bool number(const char* text, double& out) {
    char* end = nullptr;
    out = std::strtod(text, &end);
    return end != text && *end == '\0';
}

}  // namespace

int main(int argc, char** argv) {
    std::signal(SIGPIPE, SIG_IGN);
    kestrel::hil::HostOptions options;
    std::string scenario_path, params_path = kestrel::platform::board_params_path(), summary;
    double duration = -1.0;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        const bool has_value = i + 1 < argc;
        double value = 0.0;
        if (arg == "--hil-socket" && has_value) {
            options.socket_path = argv[++i];
        } else if (arg == "--link" && has_value) {
            options.link_path = argv[++i];
        } else if (arg == "--scenario" && has_value) {
            scenario_path = argv[++i];
        } else if (arg == "--params" && has_value) {
            params_path = argv[++i];
        } else if (arg == "--flight-params" && has_value) {
            options.flight_params_path = argv[++i];
        } else if (arg == "--summary" && has_value) {
            summary = argv[++i];
        } else if (arg == "--duration" && has_value && number(argv[++i], value) && value > 0) {
            duration = value;
        } else if (arg == "--connect-timeout" && has_value && number(argv[++i], value) &&
                   value > 0) {
            options.connect_timeout_s = value;
        } else if (arg == "--step-timeout" && has_value && number(argv[++i], value) && value > 0) {
            options.step_timeout_s = value;
        } else if (arg == "--realtime") {
            options.realtime = true;
        } else if (arg == "--no-depth") {
            options.send_depth = false;
        } else if (arg == "--quiet") {
            options.quiet = true;
        } else {
            std::cerr << "kestrel_hil_host: bad argument `" << arg << "`\n";
            usage();
            return 2;
        }
    }
    if (options.socket_path.empty()) {
        std::cerr << "kestrel_hil_host: --hil-socket PATH is required\n";
        usage();
        return 2;
    }
    std::string error;
    if (!kestrel::platform::load_params_file(params_path, options.params, error)) {
        std::cerr << "kestrel_hil_host: " << error << "\n";
        return 2;
    }
    if (scenario_path.empty()) {
        options.scenario = kestrel::sim::default_scenario();
    } else {
        const kestrel::sim::ScenarioLoad load = kestrel::sim::load_scenario_file(scenario_path);
        for (const std::string& w : load.warnings) std::cerr << "warning: " << w << "\n";
        if (!load.ok()) {
            std::cerr << "kestrel_hil_host: " << load.error << "\n";
            return 2;
        }
        options.scenario = *load.scenario;
    }
    if (duration > 0) options.scenario.duration_s = duration;

    kestrel::hil::HostResult result;
    try {
        result = kestrel::hil::run_host(options);
    } catch (const std::exception& e) {  // a scenario that cannot be built
        std::cerr << "kestrel_hil_host: " << e.what() << "\n";
        return 2;
    }
    kestrel::hil::print_host_summary(result);
    if (!summary.empty()) {
        std::ofstream out(summary);
        out << kestrel::hil::host_summary_json(result, options.scenario);
        if (!out) {
            std::cerr << "kestrel_hil_host: cannot write " << summary << "\n";
            return 2;
        }
    }
    return result.completed ? 0 : 1;
}
