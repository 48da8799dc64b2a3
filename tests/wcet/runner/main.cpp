// kestrel_wcet [--params FILE] <fixture>|--list: sets the fixture up (with FILE in place of the
// board's defaults.params, to measure the worst case under other budgets), runs its measured stage
// once between callgrind client requests (run under `valgrind --tool=callgrind --instr-atstart=no`,
// only the stage is counted), and prints the stage's work counters as one JSON object on stdout.
// Without valgrind the requests do nothing and the counters are still printed.
#include <cstdio>
#include <cstring>
#include <string>

#include "board_config.hpp"
#include "wcet_fixture.hpp"

#if defined(KESTREL_HAVE_CALLGRIND)
#include <valgrind/callgrind.h>
#define KESTREL_MEASURE_BEGIN() CALLGRIND_START_INSTRUMENTATION
#define KESTREL_MEASURE_END() CALLGRIND_STOP_INSTRUMENTATION
#else
#define KESTREL_MEASURE_BEGIN() ((void)0)
#define KESTREL_MEASURE_END() ((void)0)
#endif

namespace {

void print_json_string(const std::string& s) {
    std::putchar('"');
    for (char c : s) {
        if (c == '"' || c == '\\') std::putchar('\\');
        std::putchar(c);
    }
    std::putchar('"');
}

// Kept out of line so the measured region is one call callgrind can also name.
__attribute__((noinline)) void run_measured(kestrel::wcet::Fixture& fixture) {
    KESTREL_MEASURE_BEGIN();
    fixture.run();
    KESTREL_MEASURE_END();
}

}  // namespace

int main(int argc, char** argv) {
    if (argc == 4 && std::strcmp(argv[1], "--params") == 0) {
        kestrel::wcet::use_params_file(argv[2]);
        argv += 2;
        argc -= 2;
    }
    if (argc != 2 || std::strcmp(argv[1], "--help") == 0) {
        std::fprintf(stderr, "usage: kestrel_wcet [--params FILE] <fixture>|--list\n");
        return 2;
    }
    if (std::strcmp(argv[1], "--list") == 0) {
        for (const std::string& name : kestrel::wcet::fixture_names())
            std::printf("%s\n", name.c_str());
        return 0;
    }
    auto fixture = kestrel::wcet::make_fixture(argv[1]);
    if (!fixture) {
        std::fprintf(stderr, "kestrel_wcet: unknown fixture '%s' (--list)\n", argv[1]);
        return 2;
    }
    std::string error;
    if (!fixture->setup(error)) {
        std::fprintf(stderr, "kestrel_wcet: %s: setup failed: %s\n", argv[1], error.c_str());
        return 1;
    }
    run_measured(*fixture);
    const kestrel::wcet::FixtureReport report = fixture->report();
    std::printf("{\"fixture\": ");
    print_json_string(fixture->name());
    std::printf(", \"board\": ");
    print_json_string(kestrel::board::kName);
    std::printf(", \"stage\": ");
    print_json_string(report.stage);
    std::printf(", \"task\": ");
    print_json_string(report.task);
    std::printf(", \"status\": ");
    print_json_string(report.status);
    std::printf(", \"counters\": {");
    bool within = true;
    for (std::size_t i = 0; i < report.counters.size(); ++i) {
        const auto& c = report.counters[i];
        std::printf("%s", i ? ", " : "");
        print_json_string(c.name);
        std::printf(": {\"value\": %lld, \"budget\": %lld}", static_cast<long long>(c.value),
                    static_cast<long long>(c.budget));
        if (c.budget >= 0 && c.value > c.budget) within = false;
    }
    std::printf("}, \"within_budgets\": %s}\n", within ? "true" : "false");
    return within ? 0 : 3;
}
