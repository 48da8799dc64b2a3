// The flight-log format on its own: payload round trips, the depth compression, refusing logs
// of another board, unusable files, and no allocation per record once recording runs.
#include <gtest/gtest.h>

#include <cstdio>

#include "alloc_guard.hpp"
#include "hal/fakes.hpp"
#include "platform_linux/log/decision_diff.hpp"
#include "platform_linux/log/depth_coding.hpp"
#include "platform_linux/log/log_reader.hpp"
#include "platform_linux/log/log_writer.hpp"
#include "platform_linux/log/recording_hal.hpp"
#include "platform_linux/log/replay.hpp"
#include "replay_test_support.hpp"

namespace kestrel::flightlog::test {
namespace {

LogHeader header_for(const BoardIdentity& board) {
    LogHeader h;
    h.board = board;
    h.source = "test";
    h.params_text = params_to_text(Params());
    return h;
}

TEST(LogFormat, ParametersRoundTripExactly) {
    Params p;
    p.backend_max_speed = 0.1 + 0.2;  // not a short decimal
    p.map_pixel_skip = 3;
    const std::string text = params_to_text(p);
    Params q;
    ParamParseError error;
    ASSERT_EQ(parse_params(text.c_str(), text.size(), q, error), Status::kOk) << error.reason;
    EXPECT_EQ(params_to_text(q), text);
    EXPECT_EQ(q.backend_max_speed, p.backend_max_speed);
    EXPECT_EQ(q.map_pixel_skip, 3);
}

TEST(LogFormat, DepthFrameKeepsThePixelsTheMapperReads) {
    constexpr int kW = 13, kH = 7, kSkip = 2;
    std::vector<std::uint16_t> image(kW * kH);
    for (int i = 0; i < kW * kH; ++i)
        image[i] = static_cast<std::uint16_t>(i % 5 == 0 ? 0 : 1000 + i);
    map::DepthFrame f;
    f.stamp = Timestamp::from_us(1234);
    f.width = kW;
    f.height = kH;
    f.depth_mm = image.data();
    f.intrinsics = {100.0, 101.0, 6.5, 3.5};
    f.camera_to_body.translation() = Eigen::Vector3d(0.1, 0.0, -0.05);
    std::vector<std::uint8_t> bytes;
    ByteWriter w(bytes);
    encode_depth_frame(w, true, f, kSkip);
    ByteReader r(bytes.data(), bytes.size());
    bool has = false;
    map::DepthFrame g;
    std::vector<std::uint16_t> pixels;
    ASSERT_TRUE(decode_depth_frame(r, has, g, pixels));
    ASSERT_TRUE(has);
    EXPECT_EQ(g.stamp.us(), 1234);
    EXPECT_EQ(g.width, kW);
    EXPECT_EQ(g.height, kH);
    EXPECT_EQ(g.intrinsics.cx, 6.5);
    EXPECT_TRUE(g.camera_to_body.isApprox(f.camera_to_body, 0.0));
    for (int v = 0; v < kH; ++v) {
        for (int u = 0; u < kW; ++u) {
            const std::uint16_t want = (u % kSkip == 0 && v % kSkip == 0) ? image[v * kW + u] : 0;
            EXPECT_EQ(g.depth_mm[v * g.row_stride + u], want) << u << "," << v;
        }
    }
}

TEST(LogFormat, CycleDiffNamesTheFieldAndIgnoresStageTimes) {
    tracker::CycleStatus a;
    a.expansions = 10;
    a.target_distance_m = 2.5;
    tracker::CycleStatus b = a;
    b.total_us = 999;  // wall clock: not compared
    b.front_us = 7;
    FieldDiff d;
    EXPECT_FALSE(diff_cycle(a, b, d));
    b.target_distance_m = std::nextafter(2.5, 3.0);
    ASSERT_TRUE(diff_cycle(a, b, d));
    EXPECT_EQ(d.field, "target_distance_m");
    b = a;
    b.state = tracker::TrackerState::kHold;
    ASSERT_TRUE(diff_cycle(a, b, d));
    EXPECT_EQ(d.field, "state");
    EXPECT_NE(d.replayed.find("HOLD"), std::string::npos);
}

TEST(LogFormat, LogFromAnotherBoardIsRefused) {
    const std::string path = temp_path("other_board.klog");
    const RemoveOnExit remove_log{path};
    BoardIdentity other = this_board();
    other.name = "no-such-board";
    {
        LogWriter w;
        ASSERT_TRUE(w.open(path, header_for(other)));
    }
    ReplayResult r = replay_log(path);
    EXPECT_FALSE(r.usable);
    EXPECT_NE(r.error.find("board `no-such-board`"), std::string::npos) << r.error;
    EXPECT_NE(r.error.find(std::string("this build is board `") + this_board().name),
              std::string::npos)
        << r.error;

    // Same name, other capacities.
    BoardIdentity smaller = this_board();
    smaller.capacities += "map_xy=128;";
    {
        LogWriter w;
        ASSERT_TRUE(w.open(path, header_for(smaller)));
    }
    r = replay_log(path);
    EXPECT_FALSE(r.usable);
    EXPECT_NE(r.error.find("same board and capacities"), std::string::npos) << r.error;
}

TEST(LogFormat, UnusableFilesSayWhy) {
    const std::string path = temp_path("not_a_log.klog");
    const RemoveOnExit remove_log{path};
    write_bytes(path, std::vector<std::uint8_t>(64, 'x'));
    ReplayResult r = replay_log(path);
    EXPECT_FALSE(r.usable);
    EXPECT_NE(r.error.find("bad magic"), std::string::npos) << r.error;
    r = replay_log(temp_path("does_not_exist.klog"));
    EXPECT_FALSE(r.usable);
    EXPECT_NE(r.error.find("cannot open"), std::string::npos) << r.error;
    write_bytes(path, std::vector<std::uint8_t>(kMagic, kMagic + 8));
    r = replay_log(path);
    EXPECT_FALSE(r.usable);
    EXPECT_NE(r.error.find("shorter"), std::string::npos) << r.error;
}

TEST(LogFormat, BudgetWarnsOnceThroughTheLogAndStops) {
    const std::string path = temp_path("budget_unit.klog");
    const RemoveOnExit remove_log{path};
    hal::FakeLog<4> log;
    LogWriter w;
    const std::uint64_t header_bytes = 12 + kRecordOverhead + 8192 * 4;  // generous
    ASSERT_TRUE(w.open(path, header_for(this_board()), header_bytes, &log));
    const std::uint64_t budget = w.bytes() + 5000;  // about 290 clock records
    ASSERT_TRUE(w.open(path, header_for(this_board()), budget, &log));
    hal::ManualClock clock;
    RecordingClock recording(clock, w);
    for (int i = 0; i < 1000; ++i) (void)recording.now();
    EXPECT_TRUE(w.budget_reached());
    EXPECT_FALSE(w.recording());
    EXPECT_LE(w.bytes(), budget);
    ASSERT_EQ(log.lines().size(), 1u);
    EXPECT_EQ(log.lines()[0].level, hal::LogLevel::kWarning);
    w.close();
    LogReader reader;
    ASSERT_TRUE(reader.open(path));
    Record rec;
    std::size_t clocks = 0;
    while (reader.next(rec) == ReadStatus::kOk) clocks += rec.type == RecordType::kClock;
    EXPECT_EQ(reader.status(), ReadStatus::kEnd);
    EXPECT_TRUE(reader.budget_reached());
    EXPECT_GT(clocks, 100u);
    EXPECT_LT(clocks, 1000u);
}

TEST(LogFormat, RecordingAllocatesNothingPerRecord) {
    const std::string path = temp_path("noheap.klog");
    const RemoveOnExit remove_log{path};
    LogWriter w;
    ASSERT_TRUE(w.open(path, header_for(this_board())));
    hal::ManualClock clock;
    hal::FakeAutopilotLink<8> link;
    hal::FakeDepthCamera depth;
    std::vector<std::uint16_t> image(64 * 48, 1500);
    map::DepthFrame frame;
    frame.width = 64;
    frame.height = 48;
    frame.depth_mm = image.data();
    frame.intrinsics = {50.0, 50.0, 32.0, 24.0};
    RecordingClock rc(clock, w);
    RecordingAutopilotLink rl(link, w);
    RecordingDepthCamera rd(depth, w, 2);
    RecordingObserver ro(w, nullptr);
    hal::VehicleState state;
    (void)rc.now();  // warm up stdio
    {
        kestrel::test::NoHeapScope guard("recording");
        for (int i = 0; i < 200; ++i) {
            clock.advance(Duration::from_ms(5));
            (void)rc.now();
            link.set_state(state);
            (void)rl.poll_state(state);
            (void)rl.health();
            (void)rl.send_setpoint(hal::Setpoint{});
            depth.inject(frame);
            map::DepthFrame out;
            (void)rd.poll(out);
            ro.on_cycle(tracker::CycleStatus{});
        }
    }
    EXPECT_TRUE(w.recording());
    EXPECT_FALSE(w.failed());
}

}  // namespace
}  // namespace kestrel::flightlog::test
