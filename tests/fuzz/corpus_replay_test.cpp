// Replays every committed corpus input (tests/fuzz/corpus/<target>/*) through its fuzz target
// with the normal toolchain, so host, host-debug (ASan/UBSan) and the qemu boards all re-check
// what the fuzzer once found. A target that breaks an invariant traps, failing the test.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "fuzz_targets.hpp"

namespace kestrel::fuzz {
namespace {

namespace fs = std::filesystem;
using Target = int (*)(const std::uint8_t*, std::size_t);

std::vector<std::uint8_t> read_file(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(in),
                                     std::istreambuf_iterator<char>());
}

std::vector<fs::path> corpus_files(const std::string& target) {
    std::vector<fs::path> files;
    const fs::path dir = fs::path(KESTREL_FUZZ_CORPUS_DIR) / target;
    if (!fs::is_directory(dir)) return files;
    for (const fs::directory_entry& entry : fs::directory_iterator(dir)) {
        if (entry.is_regular_file()) files.push_back(entry.path());
    }
    std::sort(files.begin(), files.end());  // a stable order for readable failures
    return files;
}

void replay(const std::string& target, Target run) {
    const std::vector<fs::path> files = corpus_files(target);
    ASSERT_FALSE(files.empty()) << "no corpus for " << target;
    for (const fs::path& file : files) {
        SCOPED_TRACE(file.string());
        const std::vector<std::uint8_t> bytes = read_file(file);
        // data() of an empty vector may be null; libFuzzer passes a valid pointer always.
        const std::uint8_t empty = 0;
        EXPECT_EQ(run(bytes.empty() ? &empty : bytes.data(), bytes.size()), 0);
    }
}

TEST(FuzzCorpusReplay, MavlinkParser) { replay("mavlink_parser", fuzz_mavlink_parser); }
TEST(FuzzCorpusReplay, ScenarioParser) { replay("scenario_parser", fuzz_scenario_parser); }
TEST(FuzzCorpusReplay, ParamsParser) { replay("params_parser", fuzz_params_parser); }
TEST(FuzzCorpusReplay, PredictorStream) { replay("predictor_stream", fuzz_predictor_stream); }

// Inputs that once broke an invariant (docs/fuzzing.md, Findings): they must stay in the corpus.
TEST(FuzzCorpusReplay, KnownRegressionsAreInTheCorpus) {
    const char* const regressions[][2] = {
        {"scenario_parser", "regression_number_overflow.json"},
        {"scenario_parser", "regression_huge_waypoint_time.json"},
    };
    for (const auto& r : regressions) {
        const fs::path file = fs::path(KESTREL_FUZZ_CORPUS_DIR) / r[0] / r[1];
        EXPECT_TRUE(fs::is_regular_file(file)) << file;
    }
}

TEST(FuzzCorpusReplay, EmptyAndTinyInputsAreHarmless) {
    const std::uint8_t bytes[8] = {0xFD, 0xFD, 0xFE, 0, 1, 2, 3, 4};
    for (std::size_t n = 0; n <= sizeof bytes; ++n) {
        EXPECT_EQ(fuzz_mavlink_parser(bytes, n), 0);
        EXPECT_EQ(fuzz_scenario_parser(bytes, n), 0);
        EXPECT_EQ(fuzz_params_parser(bytes, n), 0);
        EXPECT_EQ(fuzz_predictor_stream(bytes, n), 0);
    }
}

}  // namespace
}  // namespace kestrel::fuzz
