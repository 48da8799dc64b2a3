// Fuzz targets: one plain function per input surface, shared by the libFuzzer executables
// (kestrel_fuzz_<name>, preset "fuzz") and the corpus replay test (kestrel_test_fuzz). Each
// feeds `data` to the code under test and checks that code's invariants, calling
// fuzz_invariant_failed() (which traps) on a violation. They return 0, as libFuzzer expects.
#pragma once

#include <cstddef>
#include <cstdint>

namespace kestrel::fuzz {

// MAVLink 2 byte-at-a-time parser, optional signing verification, and every message decoder.
int fuzz_mavlink_parser(const std::uint8_t* data, std::size_t size);
// Scenario JSON parser (platform_linux/sim), and building a scenario that parses (bounded).
int fuzz_scenario_parser(const std::uint8_t* data, std::size_t size);
// Parameter-file parser (core/params).
int fuzz_params_parser(const std::uint8_t* data, std::size_t size);
// A stream of observations into the TargetPredictor front end.
int fuzz_predictor_stream(const std::uint8_t* data, std::size_t size);

// Prints what was violated to stderr and traps (so libFuzzer and gtest both see a crash).
[[noreturn]] void fuzz_invariant_failed(const char* target, const char* what);

}  // namespace kestrel::fuzz

#define KESTREL_FUZZ_CHECK(target, condition)                                         \
    do {                                                                              \
        if (!(condition)) ::kestrel::fuzz::fuzz_invariant_failed(target, #condition); \
    } while (false)
