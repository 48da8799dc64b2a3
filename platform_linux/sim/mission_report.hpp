// The mission summary: report.json (everything outside "timing" is deterministic: the same
// scenario, parameters and seed give the same bytes) and the terminal summary.
#pragma once

#include <nlohmann/json.hpp>
#include <ostream>

#include "platform_linux/sim/mission.hpp"

namespace kestrel::sim {

nlohmann::json mission_report_json(const MissionResult& result);
void print_mission_summary(const MissionResult& result, std::ostream& out);

}  // namespace kestrel::sim
