// The command line of `kestrel_bench track` (flags: suite_track.hpp), parsed into TrackOptions.
#pragma once

#include <cstdint>
#include <iterator>
#include <string>
#include <vector>

#include "platform_linux/sim/target_motion.hpp"
#include "suites.hpp"

namespace kestrel::bench {

// Missions per scenario at most; it also keeps the seeds of the scenarios apart.
constexpr int kTrackMaxMissions = 1000000;
// The target scenarios flown (sim::kTargetScenarios: simple, medium, hard).
constexpr int kTrackScenarioCount = static_cast<int>(std::size(sim::kTargetScenarios));

struct TrackShard {
    int index = 0;
    int count = 1;
    bool contains(int mission) const { return mission % count == index; }
};

struct TrackOptions {
    std::vector<int> scenarios;  // indices into sim::kTargetScenarios
    int missions = 200;
    TrackShard shard;
    std::string missions_out;
    std::vector<std::string> merge;  // non-empty: merge these files, fly nothing
    std::string params_path;         // empty: the board's defaults.params
    bool ground_truth = false;
    double duration_s = 40.0;
    int jobs = 1;
};

extern const char* const kTrackFlags;  // one line naming every flag, for error messages

// On failure returns false and says why in `error` (naming the flag and the bad value).
bool parse_track_options(const SuiteArgs& args, TrackOptions& o, std::string& error);

// Parses "i/n" with 0 <= i < n; on failure returns false and says why in `error`.
bool parse_track_shard(const std::string& text, TrackShard& shard, std::string& error);

}  // namespace kestrel::bench
