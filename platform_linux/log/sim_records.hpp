// Side records of simulator logs: what the report needs that the flight software never saw
// (the world, the target's and the vehicle's true paths, the mission's scores).
#pragma once

#include <nlohmann/json.hpp>

#include "platform_linux/log/log_reader.hpp"
#include "platform_linux/log/log_writer.hpp"
#include "platform_linux/sim/mission_trace.hpp"
#include "platform_linux/sim/world.hpp"

namespace kestrel::flightlog {

void record_sim_world(LogWriter& writer, const std::string& name, const sim::World& world);
void record_sim_sample(LogWriter& writer, const sim::TraceSample& sample);
// The mission's report.json as recorded (its "timing" is the recording run's wall clock).
void record_sim_summary(LogWriter& writer, const nlohmann::json& report);

// Rebuilds what the side records carry; false for a record that does not decode.
struct SimSideData {
    bool has_world = false;
    sim::MissionTrace trace;  // name, bounds, obstacles, samples (no plan timings)
    bool has_summary = false;
    nlohmann::json summary;
};
bool add_side_record(const Record& record, SimSideData& data);

}  // namespace kestrel::flightlog
