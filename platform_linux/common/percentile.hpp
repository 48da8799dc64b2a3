// Nearest-rank percentiles, the one definition every report and benchmark uses.
#pragma once

#include <vector>

namespace kestrel::platform {

// q in [0, 1] of values already sorted ascending; 0 for an empty set.
double percentile_sorted(const std::vector<double>& sorted, double q);
// The same of unsorted values (sorts a copy).
double percentile(std::vector<double> values, double q);

}  // namespace kestrel::platform
