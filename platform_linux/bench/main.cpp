// kestrel_bench <suite> [--json] [suite flags]: one executable for every benchmark suite.
#include <iostream>
#include <string>

#include "suite_backend.hpp"
#include "suite_map.hpp"
#include "suite_search.hpp"
#include "suite_track.hpp"
#include "suites.hpp"

namespace {

using kestrel::bench::Suite;

const Suite kSuites[] = {
    {"base", "fixed-capacity containers and the random generator", kestrel::bench::run_base_suite},
    {"predict", "target motion prediction, paper Table I (--quick: 3 missions)",
     kestrel::bench::run_predict_suite},
    {"predict_tune", "how the bezier variant was tuned (seeds disjoint from predict's)",
     kestrel::bench::run_predict_tune_suite},
    {"map", "rolling occupancy map: depth-frame integration, box queries, memory",
     kestrel::bench::run_map_suite},
    {"search", "front end: kinodynamic search + corridor, Table II scenarios",
     kestrel::bench::run_search_suite},
    {"backend", "spatial-temporal trajectory optimization in a corridor (--quick)",
     kestrel::bench::run_backend_suite},
    {"track", "closed-loop simulated missions, paper Table II (--quick: 3 per scenario)",
     kestrel::bench::run_track_suite},
};

int usage() {
    std::cerr << "usage: kestrel_bench <suite> [--json] [suite flags]\nsuites:\n";
    for (const Suite& suite : kSuites)
        std::cerr << "  " << suite.name << "  " << suite.description << "\n";
    return 2;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 2) return usage();
    const std::string name = argv[1];
    bool json = false;
    kestrel::bench::SuiteArgs args;
    for (int i = 2; i < argc; ++i) {
        const std::string arg = argv[i];
        if (arg == "--json") {
            json = true;
        } else {
            args.extra.push_back(arg);
        }
    }
    args.text = json ? &std::cerr : &std::cout;
    for (const Suite& suite : kSuites) {
        if (name != suite.name) continue;
        nlohmann::json rows = nlohmann::json::array();
        const int rc = suite.run(args, rows);
        if (json) {
            std::cout << nlohmann::json{{"suite", name}, {"rows", rows}}.dump(2) << "\n";
        }
        return rc;
    }
    std::cerr << "kestrel_bench: unknown suite '" << name << "'\n";
    return usage();
}
