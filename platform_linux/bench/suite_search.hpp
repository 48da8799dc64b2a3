// The `search` suite of kestrel_bench: front-end (kinodynamic search + corridor) on the paper's
// Table II scenarios. Register as {"search", "...", kestrel::bench::run_search_suite}.
#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>

#include "suite_backend.hpp"
#include "suites.hpp"

namespace kestrel::bench {

int run_search_suite(const SuiteArgs& args, nlohmann::json& rows);

// The corridors, start and end states of the successful queries of one Table II scenario
// ("simple", "medium", "hard") over `instances` worlds, evenly subsampled to at most max_cases.
BackendScenario search_backend_scenario(const std::string& scenario, int instances,
                                        std::size_t max_cases);

}  // namespace kestrel::bench
