// Small helpers every benchmark suite shares.
#pragma once

#include <string>
#include <vector>

#include "platform_linux/common/percentile.hpp"
#include "suites.hpp"

namespace kestrel::bench {

using platform::percentile;

// For suites whose only flag is --quick: sets `quick`, or prints the usage and returns false.
bool parse_quick_flag(const SuiteArgs& args, const char* suite, bool& quick);

}  // namespace kestrel::bench
