#include "platform_linux/bench/suite_track_options.hpp"

#include <cmath>
#include <cstdlib>

namespace kestrel::bench {

const char* const kTrackFlags =
    "flags: --scenario simple|medium|hard|all, --missions N, --quick, --shard i/n, "
    "--missions-out FILE, --merge FILE..., --ground-truth-prediction, --duration S, --jobs N, "
    "--params FILE";

namespace {

bool parse_int(const std::string& s, int lo, int hi, int& out) {
    char* end = nullptr;
    const long v = std::strtol(s.c_str(), &end, 10);
    if (s.empty() || *end != '\0' || v < lo || v > hi) return false;
    out = static_cast<int>(v);
    return true;
}

bool reject(std::string& error, std::string message) {
    error = std::move(message);
    return false;
}

bool is_value_flag(const std::string& flag) {
    for (const char* f : {"--scenario", "--missions", "--shard", "--missions-out", "--duration",
                          "--jobs", "--params"})
        if (flag == f) return true;
    return false;
}

}  // namespace

bool parse_track_options(const SuiteArgs& args, TrackOptions& o, std::string& error) {
    bool quick = false, missions_set = false;
    std::vector<std::string> run_flags;  // flags that make no sense with --merge
    const std::vector<std::string>& a = args.extra;
    for (int i = 0; i < kTrackScenarioCount; ++i) o.scenarios.push_back(i);
    for (std::size_t i = 0; i < a.size(); ++i) {
        const std::string& flag = a[i];
        if (flag != "--merge" && flag != "--quick") run_flags.push_back(flag);
        if (flag == "--quick") {
            quick = true;
        } else if (flag == "--ground-truth-prediction") {
            o.ground_truth = true;
        } else if (flag == "--merge") {
            while (i + 1 < a.size() && a[i + 1].rfind("--", 0) != 0) o.merge.push_back(a[++i]);
            if (o.merge.empty()) return reject(error, "--merge expects at least one FILE");
        } else if (!is_value_flag(flag)) {
            return reject(error, "unknown flag " + flag);
        } else if (i + 1 == a.size()) {
            return reject(error, flag + " expects a value");
        } else if (flag == "--scenario") {
            const std::string& v = a[++i];
            o.scenarios.clear();
            for (int s = 0; s < kTrackScenarioCount; ++s) {
                if (v == "all" || v == sim::kTargetScenarios[s].name) o.scenarios.push_back(s);
            }
            if (o.scenarios.empty())
                return reject(error, "--scenario expects simple|medium|hard|all, got `" + v + "`");
        } else if (flag == "--missions") {
            if (!parse_int(a[++i], 1, kTrackMaxMissions, o.missions))
                return reject(error,
                              "--missions expects an integer in [1, 1000000], got `" + a[i] + "`");
            missions_set = true;
        } else if (flag == "--shard") {
            if (!parse_track_shard(a[++i], o.shard, error)) return false;
        } else if (flag == "--missions-out") {
            o.missions_out = a[++i];
        } else if (flag == "--params") {
            o.params_path = a[++i];
        } else if (flag == "--duration") {
            char* end = nullptr;
            const std::string& v = a[++i];
            o.duration_s = std::strtod(v.c_str(), &end);
            if (v.empty() || *end != '\0' || !std::isfinite(o.duration_s) || o.duration_s <= 0.0)
                return reject(error,
                              "--duration expects a positive number of seconds, got `" + v + "`");
        } else if (flag == "--jobs") {
            if (!parse_int(a[++i], 1, 256, o.jobs))
                return reject(error, "--jobs expects an integer in [1, 256], got `" + a[i] + "`");
        }
    }
    if (!o.merge.empty() && !run_flags.empty())
        return reject(error,
                      "--merge combines files and flies nothing; it takes no " + run_flags[0]);
    if (quick && !missions_set) o.missions = 3;
    return true;
}

bool parse_track_shard(const std::string& text, TrackShard& shard, std::string& error) {
    const std::size_t slash = text.find('/');
    int i = 0, n = 0;
    if (slash == std::string::npos || !parse_int(text.substr(0, slash), 0, kTrackMaxMissions, i) ||
        !parse_int(text.substr(slash + 1), 1, kTrackMaxMissions, n) || i >= n) {
        error = "--shard expects i/n with 0 <= i < n, got `" + text + "`";
        return false;
    }
    shard = TrackShard{i, n};
    return true;
}

}  // namespace kestrel::bench
