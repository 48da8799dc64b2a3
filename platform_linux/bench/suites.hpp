// kestrel_bench suites. Each fills `rows` with one JSON object per measured configuration and
// writes its human-readable table to `text` (stderr when --json is given, so stdout carries
// exactly one JSON document).
#pragma once

#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

namespace kestrel::bench {

struct SuiteArgs {
    std::vector<std::string> extra;  // suite-specific flags
    std::ostream* text = nullptr;
};

using SuiteFn = int (*)(const SuiteArgs& args, nlohmann::json& rows);

struct Suite {
    const char* name;
    const char* description;
    SuiteFn run;
};

int run_base_suite(const SuiteArgs& args, nlohmann::json& rows);
int run_predict_suite(const SuiteArgs& args, nlohmann::json& rows);
int run_predict_tune_suite(const SuiteArgs& args, nlohmann::json& rows);

}  // namespace kestrel::bench
