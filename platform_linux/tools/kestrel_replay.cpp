// kestrel_replay: re-runs the flight stack on a flight log's inputs and compares its decisions
// with the logged ones, bit for bit (docs/flight_log.md).
//
//   kestrel_replay LOG [--csv DIR] [--report DIR] [--quiet]
//
// --csv writes cycles.csv, setpoints.csv and commands.csv (the replayed decisions, each with
// whether it matched the log) and, for a simulator log, truth.csv (the recorded truth samples:
// where the person and the vehicle really were, for analyses of a mission); --report writes
// report.json and report.html like kestrel_sim, from what the log carries. Exit codes: 0 every
// decision matched an intact log; 1 a divergence, or a damaged log whose intact part was replayed;
// 2 bad arguments or an unusable log (unreadable header, another board, bad parameters).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

#include "platform_linux/log/replay.hpp"
#include "platform_linux/log/sim_records.hpp"
#include "platform_linux/sim/report_html.hpp"
#include "tracker/tracker_types.hpp"

namespace {

using namespace kestrel;

constexpr const char* kUsage = "usage: kestrel_replay LOG [--csv DIR] [--report DIR] [--quiet]\n";

struct Args {
    std::string log;
    std::string csv;
    std::string report;
    bool quiet = false;
};

bool parse_args(int argc, char** argv, Args& args, std::string& error) {
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if ((a == "--csv" || a == "--report") && i + 1 < argc) {
            (a == "--csv" ? args.csv : args.report) = argv[++i];
        } else if (a == "--quiet") {
            args.quiet = true;
        } else if (a == "--help" || a == "-h") {
            std::cout << kUsage;
            std::exit(0);
        } else if (!a.empty() && a[0] != '-' && args.log.empty()) {
            args.log = a;
        } else {
            error = "bad argument `" + a + "`";
            return false;
        }
    }
    if (args.log.empty()) error = "no log file given";
    return !args.log.empty();
}

std::FILE* open_csv(const std::filesystem::path& path, const char* header) {
    std::FILE* f = std::fopen(path.string().c_str(), "w");
    if (f != nullptr) std::fputs(header, f);
    return f;
}

// The simulator's truth samples (10 Hz, mission time: seconds since tracking began).
bool write_truth_csv(const std::filesystem::path& path, const sim::MissionTrace& trace) {
    std::FILE* f = open_csv(path,
                            "t_s,target_x,target_y,target_z,uav_x,uav_y,uav_z,state,distance_m,"
                            "target_visible,clearance_m,yaw\n");
    if (f == nullptr) return false;
    for (const sim::TraceSample& s : trace.samples) {
        std::fprintf(f, "%.6f,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%s,%.17g,%d,%.17g,%.17g\n", s.t,
                     s.target.x(), s.target.y(), s.target.z(), s.vehicle.x(), s.vehicle.y(),
                     s.vehicle.z(), trace.state_name(s.state).c_str(), s.horizontal_distance,
                     s.target_visible ? 1 : 0, s.clearance, s.yaw);
    }
    return std::fclose(f) == 0;
}

}  // namespace

int main(int argc, char** argv) {
    Args args;
    std::string error;
    if (!parse_args(argc, argv, args, error)) {
        std::cerr << "kestrel_replay: " << error << "\n" << kUsage;
        return 2;
    }
    std::FILE* cycles_csv = nullptr;
    std::FILE* setpoints_csv = nullptr;
    std::FILE* commands_csv = nullptr;
    if (!args.csv.empty()) {
        std::error_code ec;
        std::filesystem::create_directories(args.csv, ec);
        const std::filesystem::path dir(args.csv);
        cycles_csv = open_csv(dir / "cycles.csv",
                              "t_s,state,reason,outcome,safety_ok,search,grid,corridor,backend,"
                              "validation,expansions,cubes,backend_iterations,pieces,"
                              "target_distance_m,matched\n");
        setpoints_csv =
            open_csv(dir / "setpoints.csv",
                     "t_s,px,py,pz,vx,vy,vz,ax,ay,az,yaw,yaw_rate,link_status,matched\n");
        commands_csv = open_csv(dir / "commands.csv", "command,value,matched\n");
        if (cycles_csv == nullptr || setpoints_csv == nullptr || commands_csv == nullptr) {
            std::cerr << "kestrel_replay: cannot write CSV files in " << args.csv << "\n";
            return 2;
        }
    }

    flightlog::ReplayOptions options;
    flightlog::SimSideData side;
    int last_state = 0;
    std::uint64_t setpoint_count = 0;
    sim::MissionTrace setpoint_trace;  // flight logs: the commanded path, for the HTML report
    options.on_side_record = [&](const flightlog::Record& r) {
        flightlog::add_side_record(r, side);
    };
    options.on_cycle = [&](const tracker::CycleStatus& s, bool matched) {
        last_state = static_cast<int>(s.state);
        if (cycles_csv == nullptr) return;
        std::fprintf(cycles_csv, "%.6f,%s,%s,%s,%d,%d,%d,%d,%d,%d,%u,%u,%d,%d,%.17g,%d\n",
                     s.stamp.seconds(), tracker::to_string(s.state), tracker::to_string(s.reason),
                     tracker::to_string(s.outcome), s.safety_ok ? 1 : 0, static_cast<int>(s.search),
                     static_cast<int>(s.grid), static_cast<int>(s.corridor),
                     static_cast<int>(s.backend), static_cast<int>(s.validation), s.expansions,
                     s.cubes, s.backend_iterations, s.pieces, s.target_distance_m, matched ? 1 : 0);
    };
    options.on_setpoint = [&](const hal::Setpoint& s, Status returned, bool matched) {
        if (setpoint_count++ % 5 == 0) {
            sim::TraceSample sample;
            sample.t = s.stamp.seconds();
            sample.vehicle = s.position;
            sample.target = s.position;  // unknown in a flight log
            sample.state = last_state;
            sample.yaw = s.yaw;
            setpoint_trace.samples.push_back(sample);
        }
        if (setpoints_csv == nullptr) return;
        std::fprintf(
            setpoints_csv,
            "%.6f,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%s,%d\n",
            s.stamp.seconds(), s.position.x(), s.position.y(), s.position.z(), s.velocity.x(),
            s.velocity.y(), s.velocity.z(), s.acceleration.x(), s.acceleration.y(),
            s.acceleration.z(), s.yaw, s.yaw_rate, to_string(returned), matched ? 1 : 0);
    };
    options.on_command = [&](hal::AutopilotCommand c, double value, bool matched) {
        if (commands_csv != nullptr)
            std::fprintf(commands_csv, "%d,%.17g,%d\n", static_cast<int>(c), value,
                         matched ? 1 : 0);
    };

    const flightlog::ReplayResult result = flightlog::replay_log(args.log, options);
    for (std::FILE* f : {cycles_csv, setpoints_csv, commands_csv})
        if (f != nullptr) std::fclose(f);
    if (!args.csv.empty() && side.has_world &&
        !write_truth_csv(std::filesystem::path(args.csv) / "truth.csv", side.trace)) {
        std::cerr << "kestrel_replay: cannot write truth.csv in " << args.csv << "\n";
        return 2;
    }
    const std::string summary = flightlog::describe(result);
    if (!result.usable) {
        std::cerr << "kestrel_replay: " << args.log << ": " << summary;
        return 2;
    }
    if (!args.quiet || result.diverged || !result.intact()) std::cout << summary;

    if (!args.report.empty()) {
        nlohmann::json report = side.has_summary ? side.summary : nlohmann::json::object();
        nlohmann::json replay = {
            {"log", args.log},
            {"source", result.header.source},
            {"board", result.header.board.name},
            {"identical", result.identical()},
            {"intact", result.intact()},
            {"budget_reached", result.budget_reached},
            {"ticks", result.ticks},
            {"cycles_compared", result.cycles_compared},
            {"setpoints_compared", result.setpoints_compared},
            {"commands_compared", result.commands_compared},
            {"mismatches", result.mismatches},
            {"final_state",
             tracker::to_string(static_cast<tracker::TrackerState>(result.final_state))},
        };
        if (!result.read_error.empty()) replay["log_error"] = result.read_error;
        if (result.diverged) {
            replay["first_divergence"] = {{"record", result.first.record_index},
                                          {"offset", result.first.offset},
                                          {"what", result.first.what},
                                          {"field", result.first.diff.field},
                                          {"recorded", result.first.diff.recorded},
                                          {"replayed", result.first.diff.replayed}};
        }
        if (!side.has_summary) {
            report["name"] = result.header.source + " flight log";
            report["not_in_log"] = {"world and obstacles", "target truth",
                                    "collisions and clearance", "tracking rate", "stage times"};
            replay["vehicle_path"] = "commanded setpoints (the vehicle's own path is not traced)";
        }
        report["replay"] = replay;
        sim::MissionTrace trace = side.has_world ? side.trace : setpoint_trace;
        if (!side.has_world) {
            trace.name = result.header.source + " flight log";
            for (int s = 0; s < static_cast<int>(tracker::TrackerState::kCount); ++s)
                trace.state_names.emplace_back(
                    tracker::to_string(static_cast<tracker::TrackerState>(s)));
        }
        std::error_code ec;
        std::filesystem::create_directories(args.report, ec);
        const std::filesystem::path dir(args.report);
        std::ofstream json_file(dir / "report.json");
        json_file << report.dump(2) << "\n";
        std::ofstream html_file(dir / "report.html");
        sim::write_report_html(trace, report, html_file);
        if (!json_file || !html_file) {
            std::cerr << "kestrel_replay: cannot write the report in " << args.report << "\n";
            return 2;
        }
        if (!args.quiet) std::cout << "report: " << (dir / "report.json").string() << "\n";
    }
    return result.identical() && result.intact() ? 0 : 1;
}
