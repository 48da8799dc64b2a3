// Replay: a fresh FlightStack, configured from the log's parameters, is fed the recorded inputs
// through replay hal implementations, and every decision it makes is compared with the
// recorded one, bit for bit (stage times excluded: they are wall clock). A corrupt or
// truncated log replays up to its last complete tick.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "hal/autopilot_link.hpp"
#include "platform_linux/log/decision_diff.hpp"
#include "platform_linux/log/log_format.hpp"
#include "platform_linux/log/log_reader.hpp"
#include "tracker/tracker_types.hpp"

namespace kestrel::flightlog {

struct Divergence {
    std::uint64_t record_index = 0;  // of the recorded decision (0 = header)
    std::uint64_t offset = 0;        // its file offset
    std::int64_t stamp_us = 0;       // the replayed decision's time
    std::string what;                // "cycle", "setpoint", "autopilot_command", "inputs"
    FieldDiff diff;
};

struct ReplayOptions {
    BoardIdentity board = this_board();  // what this build is; other logs are refused
    // Every replayed decision with whether it matched its recorded one.
    std::function<void(const tracker::CycleStatus&, bool matched)> on_cycle;
    std::function<void(const hal::Setpoint&, Status returned, bool matched)> on_setpoint;
    std::function<void(hal::AutopilotCommand, double value, bool matched)> on_command;
    // Side records (the simulator's world and truth), in file order.
    std::function<void(const Record&)> on_side_record;
};

struct ReplayResult {
    bool usable = false;  // false: nothing replayed (unreadable header, other board, bad params)
    std::string error;    // why not usable
    LogHeader header;
    ReadStatus read_status = ReadStatus::kOk;  // kEnd for an intact log
    std::string read_error;                    // where and what, when not kEnd
    bool budget_reached = false;               // the recorder stopped at its byte budget
    std::uint64_t records = 0;                 // intact records, header included
    std::uint64_t ticks = 0;                   // scheduler ticks replayed
    std::uint64_t cycles_compared = 0;
    std::uint64_t setpoints_compared = 0;
    std::uint64_t commands_compared = 0;
    std::uint64_t mismatches = 0;    // decisions that differed (the first is `first`)
    std::uint64_t not_compared = 0;  // replayed decisions past the end of a cut-off log
    bool tail_skipped = false;       // the last tick's inputs were cut off: not replayed
    bool diverged = false;
    Divergence first;
    std::uint64_t final_state = 0;  // tracker::TrackerState after the replay

    bool intact() const { return read_status == ReadStatus::kEnd; }
    bool identical() const { return usable && !diverged; }
};

ReplayResult replay_log(const std::string& path, const ReplayOptions& options = ReplayOptions());

// Human summary: records, cycles compared, first divergence or "identical".
std::string describe(const ReplayResult& result);

}  // namespace kestrel::flightlog
