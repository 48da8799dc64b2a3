// The `faults` object of report.json (docs/faults.md): what each injected fault did, what
// Kestrel counted, and the state changes after take-off.
#pragma once

#include <nlohmann/json.hpp>
#include <ostream>

#include "platform_linux/sim/fault_injector.hpp"

namespace kestrel::sim {

nlohmann::json fault_report_json(const FaultReport& report);
// One line per fault and one with Kestrel's counters (nothing when no fault was injected).
void print_fault_summary(const FaultReport& report, std::ostream& out);

}  // namespace kestrel::sim
