#include "platform_linux/log/replay.hpp"

#include <cstdio>
#include <memory>

#include "hal/fakes.hpp"
#include "params/params.hpp"
#include "platform_linux/log/replay_hal.hpp"
#include "tracker/flight_stack.hpp"
#include "tracker/tracker_capacities.hpp"

namespace kestrel::flightlog {

namespace {

using Stack = tracker::FlightStack<tracker::BoardCapacities>;

bool apply_command(Stack::TrackerType& tracker, const Record& r) {
    ByteReader br = r.reader();
    const auto command = static_cast<TrackerCommand>(br.u8());
    return !br.failed() && tracker.command(command);
}

}  // namespace

ReplayResult replay_log(const std::string& path, const ReplayOptions& options) {
    ReplayResult result;
    LogReader input_reader;
    LogReader decision_reader;
    if (!input_reader.open(path) || !decision_reader.open(path)) {
        result.error =
            (input_reader.error().empty() ? decision_reader.error() : input_reader.error());
        // Read to the end of the file, so that damage after the replayed part is reported too.
        Record rest;
        while (input_reader.next(rest) == ReadStatus::kOk) {
        }
        result.read_status = input_reader.status();
        return result;
    }
    result.header = input_reader.header();
    const BoardIdentity& logged = result.header.board;
    if (logged.name != options.board.name || logged.fingerprint() != options.board.fingerprint()) {
        result.error = "the log was recorded on board `" + logged.name + "` with capacities {" +
                       logged.capacities + "}; this build is board `" + options.board.name +
                       "` with capacities {" + options.board.capacities +
                       "}: replay needs the same board and capacities";
        return result;
    }
    Params params;
    ParamParseError parse_error;
    const std::string& text = result.header.params_text;
    if (parse_params(text.c_str(), text.size(), params, parse_error) != Status::kOk) {
        result.error = "the log's parameters do not parse (line " +
                       std::to_string(parse_error.line) + ": " + parse_error.reason + " " +
                       parse_error.name + ")";
        return result;
    }

    ReplayInputs inputs(input_reader, options);
    ReplayDecisions decisions(decision_reader, inputs, options, result);
    ReplayClock clock(inputs);
    ReplayAutopilotLink link(inputs, decisions);
    ReplayTargetCameras cameras(inputs);
    ReplayDepthCamera depth(inputs);
    ReplayObserver observer(decisions);
    hal::FakeLog<8> log;
    auto stack = std::make_unique<Stack>(clock, link, cameras,
                                         result.header.has_depth ? &depth : nullptr, &log);
    if (stack->configure(tracker::TrackerConfig::from_params(params)) != Status::kOk) {
        result.error = "the log's parameters do not make a valid tracker configuration";
        return result;
    }
    stack->set_observer(&observer);
    // The recorders give the stack an unrecorded stopwatch, so the log holds only the
    // scheduler's own clock reads; stage times here are zero (they are not compared).
    const hal::ManualClock stopwatch;
    stack->set_stopwatch(&stopwatch);
    result.usable = true;
    auto& tracker = stack->tracker();

    bool stop = false;
    while (!stop) {
        switch (inputs.next_group()) {
            case ReplayInputs::Group::kNone:
                stop = true;
                break;
            case ReplayInputs::Group::kExternalPrediction: {
                ByteReader br = inputs.record().reader();
                predict::TargetPrediction prediction;
                Timestamp now;
                if (decode_prediction(br, prediction, now))
                    tracker.set_external_prediction(prediction, now);
                else
                    inputs.mark_desync("external_prediction payload", "decodable", "malformed",
                                       &inputs.record());
                break;
            }
            case ReplayInputs::Group::kTrackerCommand:
                if (!apply_command(tracker, inputs.record()))
                    inputs.mark_desync("tracker_command payload", "decodable", "malformed",
                                       &inputs.record());
                break;
            case ReplayInputs::Group::kPlannerFailure: {
                ByteReader br = inputs.record().reader();
                const Timestamp until = br.time();
                if (!br.failed()) tracker.inject_planner_failure(until);
                break;
            }
            case ReplayInputs::Group::kTick:
                stack->tick();
                ++result.ticks;
                if (!inputs.desynced() && !inputs.tick_used_up())
                    inputs.mark_desync("input sequence", "more inputs in the tick",
                                       "the tick ended", nullptr);
                break;
        }
        if (inputs.desynced()) {
            // The replayed stack read hal differently from the recorded one: stop here.
            if (!result.diverged) {
                result.diverged = true;
                result.first.what = "inputs";
                result.first.record_index = inputs.desync_index();
                result.first.offset = inputs.desync_offset();
                result.first.diff = inputs.desync();
            }
            ++result.mismatches;
            stop = true;
        }
    }
    result.tail_skipped = inputs.tail_skipped();
    if (!inputs.desynced()) decisions.finish(result.tail_skipped);
    // Read to the end of the file, so that damage after the replayed part is reported too.
    Record rest;
    while (input_reader.next(rest) == ReadStatus::kOk) {
    }
    result.read_status = input_reader.status();
    result.read_error = input_reader.status() == ReadStatus::kEnd ? "" : input_reader.error();
    result.budget_reached = input_reader.budget_reached();
    result.records = input_reader.records();
    result.final_state = static_cast<std::uint64_t>(tracker.state());
    return result;
}

std::string describe(const ReplayResult& r) {
    std::string out;
    char line[512];
    if (!r.usable) return "unusable log: " + r.error + "\n";
    std::snprintf(line, sizeof line, "log: board %s, source %s, %llu intact records%s\n",
                  r.header.board.name.c_str(), r.header.source.c_str(),
                  static_cast<unsigned long long>(r.records),
                  r.budget_reached ? " (recording stopped at its byte budget)" : "");
    out += line;
    if (!r.intact() && !r.read_error.empty()) {
        out += "log damaged: " + r.read_error + "; replaying the intact part\n";
    }
    std::snprintf(line, sizeof line,
                  "replayed %llu ticks: %llu cycles, %llu setpoints, %llu autopilot commands "
                  "compared%s\n",
                  static_cast<unsigned long long>(r.ticks),
                  static_cast<unsigned long long>(r.cycles_compared),
                  static_cast<unsigned long long>(r.setpoints_compared),
                  static_cast<unsigned long long>(r.commands_compared),
                  r.tail_skipped ? " (the cut-off last tick was not replayed)" : "");
    out += line;
    if (r.not_compared > 0) {
        std::snprintf(line, sizeof line, "%llu decisions past the cut-off not compared\n",
                      static_cast<unsigned long long>(r.not_compared));
        out += line;
    }
    if (!r.diverged) {
        out += "identical: every decision matches the log bit for bit\n";
    } else {
        std::snprintf(line, sizeof line,
                      "DIVERGED at record %llu (offset %llu, t %.6f s): %s field `%s` recorded %s, "
                      "replayed %s (%llu mismatching decisions in all)\n",
                      static_cast<unsigned long long>(r.first.record_index),
                      static_cast<unsigned long long>(r.first.offset), r.first.stamp_us * 1e-6,
                      r.first.what.c_str(), r.first.diff.field.c_str(),
                      r.first.diff.recorded.c_str(), r.first.diff.replayed.c_str(),
                      static_cast<unsigned long long>(r.mismatches));
        out += line;
    }
    return out;
}

}  // namespace kestrel::flightlog
