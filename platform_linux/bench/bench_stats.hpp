// Small helpers every benchmark suite shares.
#pragma once

#include <string>
#include <vector>

#include "suites.hpp"

namespace kestrel::bench {

// Nearest-rank percentile (q in [0, 1]) of `values`; 0 for an empty set.
double percentile(std::vector<double> values, double q);

// For suites whose only flag is --quick: sets `quick`, or prints the usage and returns false.
bool parse_quick_flag(const SuiteArgs& args, const char* suite, bool& quick);

}  // namespace kestrel::bench
