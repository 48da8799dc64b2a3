// The fakes stand in for hardware in every later test, so they are tested too.
#include <gtest/gtest.h>

#include "alloc_guard.hpp"
#include "hal/fakes.hpp"

namespace kestrel::hal {
namespace {

TEST(FakeUart, FeedsReadsWritesAndDrainsWithinCapacity) {
    FakeUart<8> uart;
    std::uint8_t buffer[16] = {};
    EXPECT_EQ(uart.read(buffer, sizeof buffer).status, UartStatus::kWouldBlock);
    const std::uint8_t bytes[10] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
    EXPECT_EQ(uart.feed(bytes, 10), 8u);  // the rest does not fit
    EXPECT_EQ(uart.bytes_available(), 8u);
    const UartTransfer r = uart.read(buffer, 3);
    EXPECT_EQ(r.status, UartStatus::kOk);
    EXPECT_EQ(r.bytes, 3u);
    EXPECT_EQ(buffer[2], 3);
    EXPECT_EQ(uart.write(bytes, 10).bytes, 8u);
    EXPECT_EQ(uart.drain(buffer, sizeof buffer), 8u);
    EXPECT_EQ(buffer[7], 8);
    uart.set_closed(true);
    EXPECT_EQ(uart.read(buffer, 1).status, UartStatus::kClosed);
}

TEST(FakeTargetCameras, DeliversInjectedDetectionsInOrder) {
    FakeTargetCameras<4> cameras;
    TargetDetection d;
    for (std::uint16_t i = 0; i < 3; ++i) {
        d.tag_id = i;
        ASSERT_TRUE(cameras.inject(d));
    }
    StaticVector<TargetDetection, 2> out;
    EXPECT_EQ(cameras.poll(out), 2u);
    EXPECT_EQ(out[1].tag_id, 1);
    out.clear();
    EXPECT_EQ(cameras.poll(out), 1u);
    EXPECT_EQ(out[0].tag_id, 2);
    EXPECT_TRUE(cameras.extrinsic(0).ok());
    EXPECT_EQ(cameras.extrinsic(9).status(), Status::kNotFound);
}

TEST(FakeAutopilotLink, RecordsSetpointsAndCommandsAndScriptsState) {
    FakeAutopilotLink<4> link;
    VehicleState state;
    EXPECT_FALSE(link.poll_state(state));
    VehicleState scripted;
    scripted.position = Eigen::Vector3d(1, 2, 3);
    scripted.mode = FlightMode::kOffboard;
    link.set_state(scripted);
    ASSERT_TRUE(link.poll_state(state));
    EXPECT_EQ(state.position.z(), 3.0);
    EXPECT_FALSE(link.poll_state(state));  // nothing new
    kestrel::test::NoHeapScope guard("fake link");
    for (int i = 0; i < 10; ++i) EXPECT_EQ(link.send_setpoint(Setpoint()), Status::kOk);
    EXPECT_EQ(link.setpoints_sent(), 10u);
    EXPECT_EQ(link.setpoints().size(), 4u);
    EXPECT_EQ(link.command(AutopilotCommand::kTakeoff, 2.5), Status::kOk);
    EXPECT_EQ(link.commands().back().value, 2.5);
    LinkHealth lost;
    lost.connected = false;
    link.set_health(lost);
    EXPECT_EQ(link.send_setpoint(Setpoint()), Status::kNotReady);
}

TEST(FakeLog, KeepsTheNewestLinesTruncated) {
    FakeLog<2, 8> log;
    log.write(LogLevel::kInfo, "one");
    log.write(LogLevel::kWarning, "two");
    log.write(LogLevel::kError, "a line longer than eight");
    ASSERT_EQ(log.lines().size(), 2u);
    EXPECT_STREQ(log.lines()[0].text, "two");
    EXPECT_STREQ(log.lines()[1].text, "a line ");
    EXPECT_EQ(log.lines()[1].level, LogLevel::kError);
}

}  // namespace
}  // namespace kestrel::hal
