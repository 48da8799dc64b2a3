#include "replay_test_support.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <fstream>

#include "platform_linux/common/crc32.hpp"
#include "platform_linux/common/params_file.hpp"
#include "platform_linux/sim/scenario.hpp"

namespace kestrel::flightlog::test {

namespace {

sim::Scenario short_scenario() {
    const sim::ScenarioLoad load = sim::load_scenario_file(std::string(KESTREL_SOURCE_DIR) +
                                                           "/docs/scenarios/forest-simple.json");
    EXPECT_TRUE(load.ok()) << load.error;
    sim::Scenario s = load.ok() ? *load.scenario : sim::default_scenario();
    s.duration_s = 1.0;
    return s;
}

Params board_params() {
    Params params;
    std::string error;
    EXPECT_TRUE(platform::load_params_file(platform::board_params_path(), params, error)) << error;
    return params;
}

}  // namespace

RemoveOnExit::~RemoveOnExit() { std::remove(path.c_str()); }

// Per process: ctest may run the tests of this executable in parallel.
std::string temp_path(const char* name) {
    return ::testing::TempDir() + "kestrel_replay_" + std::to_string(::getpid()) + "_" + name;
}

sim::MissionResult record_mission(const std::string& path, std::uint64_t budget_bytes,
                                  std::string* warnings) {
    sim::MissionOptions options;
    options.measure_time = false;
    options.log_path = path;
    options.log_budget_bytes = budget_bytes;
    if (warnings != nullptr) ::testing::internal::CaptureStderr();
    sim::MissionResult result = sim::run_mission(short_scenario(), board_params(), options);
    if (warnings != nullptr) *warnings = ::testing::internal::GetCapturedStderr();
    return result;
}

const RecordedMission& recorded_mission() {
    static RecordedMission* mission = [] {
        auto* m = new RecordedMission;
        m->path = temp_path("mission.klog");
        sim::MissionOptions options;
        options.measure_time = true;  // wall-clock stage times differ in replay: not compared
        options.log_path = m->path;
        options.on_cycle = [m](const tracker::CycleStatus&) { ++m->cycles; };
        m->result = sim::run_mission(short_scenario(), board_params(), options);
        return m;
    }();
    static const RemoveOnExit cleanup{mission->path};
    return *mission;
}

std::vector<std::uint8_t> read_bytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::vector<std::uint8_t>((std::istreambuf_iterator<char>(in)),
                                     std::istreambuf_iterator<char>());
}

void write_bytes(const std::string& path, const std::vector<std::uint8_t>& bytes) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(bytes.data()),
              static_cast<std::streamsize>(bytes.size()));
}

std::vector<RecordSpan> record_spans(const std::vector<std::uint8_t>& bytes) {
    std::vector<RecordSpan> spans;
    std::size_t at = kFileHeaderLength;
    while (at + kRecordOverhead <= bytes.size()) {
        RecordSpan s;
        s.offset = at;
        s.type = static_cast<RecordType>(bytes[at]);
        std::memcpy(&s.length, &bytes[at + 1], 4);
        if (at + kRecordOverhead + s.length > bytes.size()) break;
        spans.push_back(s);
        at += kRecordOverhead + s.length;
    }
    return spans;
}

void fix_crc(std::vector<std::uint8_t>& bytes, const RecordSpan& span) {
    const std::uint32_t crc = platform::crc32(&bytes[span.offset], 5 + span.length);
    std::memcpy(&bytes[span.offset + 5 + span.length], &crc, 4);
}

}  // namespace kestrel::flightlog::test
