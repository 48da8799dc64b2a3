// The `search` suite of kestrel_bench: front-end (kinodynamic search + corridor) on the paper's
// Table II scenarios. Register as {"search", "...", kestrel::bench::run_search_suite}.
#pragma once

#include <nlohmann/json.hpp>

#include "suites.hpp"

namespace kestrel::bench {

int run_search_suite(const SuiteArgs& args, nlohmann::json& rows);

}  // namespace kestrel::bench
