// Shared pieces of the replay tests: one short recorded simulator mission (recorded once per
// test executable), and byte-level helpers to damage copies of it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "platform_linux/log/log_format.hpp"
#include "platform_linux/sim/mission.hpp"

namespace kestrel::flightlog::test {

struct RecordedMission {
    std::string path;
    sim::MissionResult result;
    std::uint64_t cycles = 0;  // planning cycles the recording run saw
};

// The docs/scenarios/forest-simple.json mission for one second after take-off, recorded to a
// temporary file (once; later calls return the same recording).
const RecordedMission& recorded_mission();

// Flies the same mission again into `path` with a byte budget; stderr of the run in `warnings`.
sim::MissionResult record_mission(const std::string& path, std::uint64_t budget_bytes,
                                  std::string* warnings = nullptr);

std::vector<std::uint8_t> read_bytes(const std::string& path);
void write_bytes(const std::string& path, const std::vector<std::uint8_t>& bytes);

// Where each record starts and its type, from a byte image of a log.
struct RecordSpan {
    std::size_t offset = 0;
    RecordType type = RecordType::kEnd;
    std::uint32_t length = 0;
};
std::vector<RecordSpan> record_spans(const std::vector<std::uint8_t>& bytes);
// Recomputes the CRC of the record at `span` (after its payload was edited).
void fix_crc(std::vector<std::uint8_t>& bytes, const RecordSpan& span);

std::string temp_path(const char* name);

// Deletes a temporary log when the test (or the process) is done with it.
struct RemoveOnExit {
    std::string path;
    ~RemoveOnExit();
};

}  // namespace kestrel::flightlog::test
