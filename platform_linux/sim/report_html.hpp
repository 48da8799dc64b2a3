// The mission's visual report: one self-contained HTML page (inline SVG and CSS; no scripts,
// fonts or network) with the top-down map (obstacles, arena, the target's path, the vehicle's
// path coloured by tracker state), the horizontal distance to the target over time against the
// tracking threshold, per-stage planning-time histograms, and the summary JSON as a table.
// Paths are decimated to at most kMaxPointsPerSeries points so a long mission stays small.
#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <ostream>

#include "platform_linux/sim/mission_trace.hpp"

namespace kestrel::sim {

inline constexpr std::size_t kMaxPointsPerSeries = 2000;

// Writes the page. `summary` is the report's JSON (normally an object: every top-level key is a
// row, nested objects flattened as a.b). Every string from the trace or the summary is escaped.
void write_report_html(const MissionTrace& trace, const nlohmann::json& summary, std::ostream& out);

}  // namespace kestrel::sim
