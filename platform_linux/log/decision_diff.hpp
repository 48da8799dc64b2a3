// Comparing a replayed decision with the recorded one, field by field.
#pragma once

#include <string>

#include "hal/autopilot_link.hpp"
#include "tracker/tracker_types.hpp"

namespace kestrel::flightlog {

// The first field that differs, with both values as text; false when equal. Doubles compare by
// bit pattern. Stage times are not compared (wall clock).
struct FieldDiff {
    std::string field;
    std::string recorded;
    std::string replayed;
};
bool diff_cycle(const tracker::CycleStatus& recorded, const tracker::CycleStatus& replayed,
                FieldDiff& out);
bool diff_setpoint(const hal::Setpoint& recorded, const hal::Setpoint& replayed, FieldDiff& out);

}  // namespace kestrel::flightlog
