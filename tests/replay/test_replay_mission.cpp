// A recorded simulator mission replays to the same decisions bit for bit; an altered decision,
// a truncated file, a flipped byte and a byte budget are each detected, and the intact part
// still replays identically.
#include <gtest/gtest.h>

#include <cstring>

#include "platform_linux/log/replay.hpp"
#include "platform_linux/log/sim_records.hpp"
#include "replay_test_support.hpp"

namespace kestrel::flightlog::test {
namespace {

TEST(Replay, RecordedMissionReplaysIdentically) {
    const RecordedMission& m = recorded_mission();
    ASSERT_TRUE(m.result.takeoff_completed);
    std::uint64_t matched_cycles = 0, setpoints = 0;
    SimSideData side;
    ReplayOptions options;
    options.on_cycle = [&](const tracker::CycleStatus&, bool matched) {
        matched_cycles += matched;
    };
    options.on_setpoint = [&](const hal::Setpoint&, Status, bool) { ++setpoints; };
    options.on_side_record = [&](const Record& r) { EXPECT_TRUE(add_side_record(r, side)); };
    const ReplayResult r = replay_log(m.path, options);
    ASSERT_TRUE(r.usable) << r.error;
    EXPECT_TRUE(r.intact()) << r.read_error;
    EXPECT_TRUE(r.identical()) << describe(r);
    EXPECT_FALSE(r.tail_skipped);
    EXPECT_EQ(r.mismatches, 0u);
    EXPECT_EQ(r.not_compared, 0u);
    EXPECT_EQ(r.cycles_compared, m.cycles);
    EXPECT_EQ(matched_cycles, m.cycles);
    EXPECT_GT(r.setpoints_compared, 0u);
    EXPECT_EQ(setpoints, r.setpoints_compared);
    EXPECT_GT(r.commands_compared, 0u);  // arm / offboard / take-off
    EXPECT_EQ(r.header.source, "kestrel_sim");
    // The side records rebuild the report's world, truth and summary.
    EXPECT_TRUE(side.has_world);
    EXPECT_EQ(side.trace.obstacles.size(), m.result.trace.obstacles.size());
    EXPECT_EQ(side.trace.samples.size(), m.result.trace.samples.size());
    ASSERT_TRUE(side.has_summary);
    EXPECT_EQ(side.summary.at("work").at("plans").get<std::uint64_t>(), m.result.plans);
}

TEST(Replay, AlteredDecisionIsReportedAsTheFirstDivergence) {
    const RecordedMission& m = recorded_mission();
    std::vector<std::uint8_t> bytes = read_bytes(m.path);
    const std::vector<RecordSpan> spans = record_spans(bytes);
    // The 5th planning cycle: bump its expansion counter (payload bytes 17..20).
    std::size_t altered = 0, cycles = 0, index = 0;
    for (std::size_t i = 0; i < spans.size(); ++i) {
        if (spans[i].type == RecordType::kCycle && ++cycles == 5) {
            altered = spans[i].offset;
            index = i;  // spans[0] is the header record, record 0
            bytes[altered + 5 + 17] ^= 0x01;
            fix_crc(bytes, spans[i]);
            break;
        }
    }
    ASSERT_GT(altered, 0u);
    const std::string path = temp_path("altered.klog");
    const RemoveOnExit remove_log{path};
    write_bytes(path, bytes);
    const ReplayResult r = replay_log(path);
    ASSERT_TRUE(r.usable) << r.error;
    EXPECT_TRUE(r.intact());  // the CRC was fixed: only the decision differs
    ASSERT_TRUE(r.diverged);
    EXPECT_EQ(r.first.what, "cycle");
    EXPECT_EQ(r.first.diff.field, "expansions");
    EXPECT_EQ(r.first.offset, altered);
    EXPECT_EQ(r.first.record_index, index);
    EXPECT_NE(r.first.diff.recorded, r.first.diff.replayed);
    EXPECT_EQ(r.mismatches, 1u);  // every other decision still matches
    EXPECT_NE(describe(r).find("DIVERGED at record " + std::to_string(index)), std::string::npos);
}

TEST(Replay, TruncatedLogNamesTheOffsetAndItsPrefixReplaysIdentically) {
    const RecordedMission& m = recorded_mission();
    std::vector<std::uint8_t> bytes = read_bytes(m.path);
    const std::vector<RecordSpan> spans = record_spans(bytes);
    ASSERT_GT(spans.size(), 200u);
    const RecordSpan& cut = spans[spans.size() / 2];
    bytes.resize(cut.offset + 3);  // inside the record's header
    const std::string path = temp_path("truncated.klog");
    const RemoveOnExit remove_log{path};
    write_bytes(path, bytes);
    const ReplayResult r = replay_log(path);
    ASSERT_TRUE(r.usable) << r.error;
    EXPECT_EQ(r.read_status, ReadStatus::kTruncated);
    EXPECT_NE(r.read_error.find("offset " + std::to_string(cut.offset)), std::string::npos)
        << r.read_error;
    EXPECT_TRUE(r.identical()) << describe(r);
    EXPECT_GT(r.cycles_compared, 0u);
    EXPECT_LT(r.cycles_compared, m.cycles);
    EXPECT_NE(describe(r).find("log damaged"), std::string::npos);
}

TEST(Replay, FlippedByteIsACrcErrorAndThePrefixReplaysIdentically) {
    const RecordedMission& m = recorded_mission();
    std::vector<std::uint8_t> bytes = read_bytes(m.path);
    const std::vector<RecordSpan> spans = record_spans(bytes);
    const RecordSpan& hit = spans[spans.size() / 3];
    bytes[hit.offset + 5 + hit.length / 2] ^= 0x40;
    const std::string path = temp_path("flipped.klog");
    const RemoveOnExit remove_log{path};
    write_bytes(path, bytes);
    const ReplayResult r = replay_log(path);
    ASSERT_TRUE(r.usable) << r.error;
    EXPECT_EQ(r.read_status, ReadStatus::kBadCrc);
    EXPECT_NE(r.read_error.find("offset " + std::to_string(hit.offset)), std::string::npos)
        << r.read_error;
    EXPECT_NE(r.read_error.find("CRC"), std::string::npos);
    EXPECT_TRUE(r.identical()) << describe(r);
    EXPECT_GT(r.cycles_compared, 0u);
}

TEST(Replay, BudgetStopsRecordingWithAWarningAndThePrefixReplays) {
    const std::string path = temp_path("budget.klog");
    const RemoveOnExit remove_log{path};
    constexpr std::uint64_t kBudget = 1u << 20;
    std::string warnings;
    record_mission(path, kBudget, &warnings);
    EXPECT_NE(warnings.find("byte budget"), std::string::npos) << warnings;
    const std::vector<std::uint8_t> bytes = read_bytes(path);
    EXPECT_LE(bytes.size(), kBudget);
    const std::vector<RecordSpan> spans = record_spans(bytes);
    ASSERT_GE(spans.size(), 2u);
    EXPECT_EQ(spans[spans.size() - 2].type, RecordType::kBudgetReached);
    EXPECT_EQ(spans.back().type, RecordType::kEnd);
    const ReplayResult r = replay_log(path);
    ASSERT_TRUE(r.usable) << r.error;
    EXPECT_TRUE(r.budget_reached);
    EXPECT_TRUE(r.intact());
    EXPECT_TRUE(r.identical()) << describe(r);
    EXPECT_GT(r.cycles_compared, 0u);
    EXPECT_LT(r.cycles_compared, recorded_mission().cycles);
}

}  // namespace
}  // namespace kestrel::flightlog::test
