// The `map` suite: depth-frame integration time, box-query time and memory of the rolling
// occupancy map for each board's capacities.
#pragma once

#include <nlohmann/json.hpp>

#include "suites.hpp"

namespace kestrel::bench {

int run_map_suite(const SuiteArgs& args, nlohmann::json& rows);

}  // namespace kestrel::bench
