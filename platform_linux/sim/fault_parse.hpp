// The scenario parser's `faults` section (docs/faults.md), kept apart from scenario_parse.cpp.
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "platform_linux/sim/fault_spec.hpp"

namespace kestrel::sim {

// Parses the `faults` array into `out`. Returns "" or one message in the scenario parser's
// style without the source: "field `faults[1].probability`: expected a number in [0, 1]".
std::string parse_faults(const nlohmann::json& faults, std::vector<FaultSpec>& out);

}  // namespace kestrel::sim
