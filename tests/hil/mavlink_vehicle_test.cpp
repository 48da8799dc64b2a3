// The HIL host's MAVLink side: the AutopilotDriver (the flight side's real driver) against the
// MavlinkVehicle around a SimAutopilot, over fake UARTs and over a real pseudo-terminal.
#include "platform_linux/hil/mavlink_vehicle.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>

#include "hal/fakes.hpp"
#include "link/autopilot_driver.hpp"
#include "link/autopilot_driver_modes.hpp"
#include "platform_linux/hil/hil_flight_io.hpp"
#include "platform_linux/hil/pseudo_terminal.hpp"
#include "platform_linux/link/termios_uart.hpp"

namespace kestrel::hil {
namespace {

constexpr Duration kStep = Duration::from_ms(5);

sim::SimAutopilot make_autopilot() {
    return sim::SimAutopilot(sim::SimAutopilotConfig{}, Eigen::Vector3d(0, 0, 0), 0.0, Timestamp());
}

// Driver and vehicle over two fake UARTs, bytes moved between them by pump().
struct FakeLink {
    hal::ManualClock clock;
    sim::SimAutopilot autopilot = make_autopilot();
    hal::FakeUart<16384> driver_uart;
    hal::FakeUart<16384> vehicle_uart;
    link::AutopilotDriver driver{driver_uart, clock, link::LinkConfig{}};
    MavlinkVehicle vehicle{autopilot, vehicle_uart};
    bool stream = false;
    int steps = 0;

    void pump() {
        std::uint8_t buffer[4096];
        std::size_t n;
        while ((n = driver_uart.drain(buffer, sizeof buffer)) > 0) vehicle_uart.feed(buffer, n);
        while ((n = vehicle_uart.drain(buffer, sizeof buffer)) > 0) driver_uart.feed(buffer, n);
    }
    // One lockstep step, as the HIL host and kestrel_flight run it.
    void step() {
        clock.advance(kStep);
        const Timestamp now = clock.now();
        autopilot.step(now);
        vehicle.transmit(now);
        pump();
        driver.service(now);
        if (stream && steps++ % 4 == 0) {  // 50 Hz, hovering where it is
            hal::Setpoint sp;
            sp.stamp = now;
            sp.position = autopilot.vehicle().position() + Eigen::Vector3d(0, 0, 0.5);
            ASSERT_NE(driver.send_setpoint(sp), Status::kNotFinite);
        }
        pump();
        vehicle.receive(now);
    }
    void run(double seconds) {
        for (int i = 0; i < static_cast<int>(seconds / kStep.seconds()); ++i) step();
    }
    // A DO_SET_MODE(offboard) straight from a foreign encoder (the driver would refuse it).
    void raw_offboard_request() {
        link::FrameEncoder encoder(1, 191);
        link::CommandLong c;
        c.command = link::mav::kCmdDoSetMode;
        c.target_system = 1;
        c.target_component = 1;
        c.param[0] = 1;
        c.param[1] = link::px4::kMainOffboard;
        std::uint8_t frame[link::kMaxFrameLength];
        const auto n = encoder.encode(c, frame, sizeof frame);
        ASSERT_TRUE(n.ok());
        vehicle_uart.feed(frame, n.value());
        vehicle.receive(clock.now());
    }
};

TEST(HilMavlinkVehicle, DriverHandshakeStreamsOdometryAndSyncsTime) {
    FakeLink l;
    l.run(1.5);
    EXPECT_TRUE(l.driver.health().connected);
    EXPECT_EQ(l.vehicle.odometry_interval_us(), 10000);  // link_state_rate_hz 100
    EXPECT_GE(l.vehicle.stats().stream_requests, 1u);
    EXPECT_TRUE(l.driver.timesync_valid());
    EXPECT_LT(std::abs(l.driver.autopilot_clock_offset().us()), 10000);  // boot clock = sim time
    hal::VehicleState s;
    ASSERT_TRUE(l.driver.poll_state(s));
    EXPECT_LT((s.position - l.autopilot.vehicle().position()).norm(), 1e-3);
    EXPECT_EQ(s.mode, hal::FlightMode::kHold);
    EXPECT_FALSE(s.armed);
    // Heartbeats at 1 Hz over 10 s.
    const auto before = l.driver.counters().heartbeats_received;
    l.run(10.0);
    EXPECT_EQ(l.driver.counters().heartbeats_received - before, 10u);
    EXPECT_EQ(l.vehicle.parser_counters().crc_errors, 0u);
    EXPECT_EQ(l.driver.parser_counters().crc_errors, 0u);
}

TEST(HilMavlinkVehicle, OffboardOnlyWhileTheSetpointStreamFlowsAndDropsOutWhenItStops) {
    FakeLink l;
    l.run(1.5);
    l.raw_offboard_request();  // no stream yet: PX4 denies
    EXPECT_EQ(l.vehicle.stats().offboard_denied, 1u);
    EXPECT_NE(l.autopilot.mode(), hal::FlightMode::kOffboard);

    ASSERT_EQ(l.driver.command(hal::AutopilotCommand::kArm), Status::kOk);
    l.run(1.5);
    EXPECT_TRUE(l.autopilot.armed());
    EXPECT_EQ(l.driver.outcome(hal::AutopilotCommand::kArm), link::CommandOutcome::kAccepted);

    l.stream = true;
    l.run(1.0);
    ASSERT_EQ(l.driver.command(hal::AutopilotCommand::kEnterOffboard), Status::kOk);
    l.run(2.0);
    EXPECT_EQ(l.autopilot.mode(), hal::FlightMode::kOffboard);
    EXPECT_EQ(l.driver.mode(), hal::FlightMode::kOffboard);
    EXPECT_EQ(l.driver.outcome(hal::AutopilotCommand::kEnterOffboard),
              link::CommandOutcome::kAccepted);
    EXPECT_TRUE(l.vehicle.stats().offboard_via_handshake);
    EXPECT_GT(l.vehicle.stats().setpoints_before_offboard, 20u);
    EXPECT_GT(l.autopilot.vehicle().position().z(), 0.2);  // flying the setpoints

    l.stream = false;  // the companion stops: PX4's offboard loss -> hold
    l.run(2.0);
    EXPECT_EQ(l.autopilot.mode(), hal::FlightMode::kHold);
    EXPECT_EQ(l.vehicle.stats().offboard_dropouts, 1u);
    EXPECT_EQ(l.driver.mode(), hal::FlightMode::kHold);
}

TEST(HilMavlinkVehicle, HoldAndLandCommandsAreAcknowledgedAndConfirmed) {
    FakeLink l;
    l.run(1.5);
    ASSERT_EQ(l.driver.command(hal::AutopilotCommand::kArm), Status::kOk);
    l.stream = true;
    l.run(1.5);
    ASSERT_EQ(l.driver.command(hal::AutopilotCommand::kEnterOffboard), Status::kOk);
    l.run(3.0);
    ASSERT_EQ(l.driver.mode(), hal::FlightMode::kOffboard);
    l.stream = false;
    ASSERT_EQ(l.driver.command(hal::AutopilotCommand::kHold), Status::kOk);
    l.run(1.5);
    EXPECT_EQ(l.driver.outcome(hal::AutopilotCommand::kHold), link::CommandOutcome::kAccepted);
    EXPECT_EQ(l.vehicle.stats().offboard_dropouts, 0u);  // asked for, not a drop-out
    ASSERT_EQ(l.driver.command(hal::AutopilotCommand::kLand), Status::kOk);
    l.run(6.0);
    EXPECT_EQ(l.driver.outcome(hal::AutopilotCommand::kLand), link::CommandOutcome::kAccepted);
    EXPECT_FALSE(l.autopilot.armed());  // landed and disarmed
}

TEST(HilPseudoTerminal, SlaveIsRawBothWaysAndDoesNotEcho) {
    PseudoTerminal pty;
    std::string error;
    ASSERT_TRUE(pty.open(error)) << error;
    platform::TermiosUart uart;
    platform::TermiosUartOptions options;
    options.device = pty.slave_path();
    ASSERT_EQ(uart.open(options), platform::UartOpenStatus::kOk) << uart.error();
    const std::uint8_t bytes[] = {'\n', '\r', 0x03, 0x11, 0x13, 0x7F, 0xFD, 0x00, 0x04, '\n'};
    ASSERT_EQ(pty.write(bytes, sizeof bytes).bytes, sizeof bytes);
    CountingUart counting(uart, uart.fd());
    ASSERT_TRUE(counting.wait_received(sizeof bytes, 2.0));
    std::uint8_t got[64];
    EXPECT_EQ(counting.read(got, sizeof got).bytes, sizeof bytes);
    EXPECT_EQ(std::memcmp(got, bytes, sizeof bytes), 0);
    usleep(20000);
    EXPECT_EQ(pty.bytes_available(), 0u);  // no echo
    ASSERT_EQ(counting.write(bytes, sizeof bytes).bytes, sizeof bytes);
    ASSERT_TRUE(pty.wait_received(sizeof bytes, 2.0));
    EXPECT_EQ(pty.read(got, sizeof got).bytes, sizeof bytes);  // no \n -> \r\n
    EXPECT_EQ(std::memcmp(got, bytes, sizeof bytes), 0);
}

TEST(HilPseudoTerminal, DriverConnectsAndEntersOffboardOverThePtyInLockstep) {
    PseudoTerminal pty;
    std::string error;
    ASSERT_TRUE(pty.open(error)) << error;
    platform::TermiosUart serial;
    platform::TermiosUartOptions options;
    options.device = pty.slave_path();
    ASSERT_EQ(serial.open(options), platform::UartOpenStatus::kOk) << serial.error();
    CountingUart uart(serial, serial.fd());
    hal::ManualClock clock;
    sim::SimAutopilot autopilot = make_autopilot();
    MavlinkVehicle vehicle(autopilot, pty);
    link::AutopilotDriver driver(uart, clock, link::LinkConfig{});
    bool stream = false;
    auto run = [&](double seconds) {
        for (int i = 0; i < static_cast<int>(seconds / kStep.seconds()); ++i) {
            clock.advance(kStep);
            const Timestamp now = clock.now();
            autopilot.step(now);
            vehicle.transmit(now);
            ASSERT_TRUE(uart.wait_received(pty.bytes_written(), 2.0));
            driver.service(now);
            if (stream && i % 4 == 0) {
                hal::Setpoint sp;
                sp.position = Eigen::Vector3d(0, 0, 1.0);
                driver.send_setpoint(sp);
            }
            ASSERT_TRUE(pty.wait_received(uart.bytes_written(), 2.0));
            vehicle.receive(now);
        }
    };
    run(1.5);
    ASSERT_TRUE(driver.health().connected);
    driver.command(hal::AutopilotCommand::kArm);
    stream = true;
    run(1.5);
    ASSERT_EQ(driver.command(hal::AutopilotCommand::kEnterOffboard), Status::kOk);
    run(2.0);
    EXPECT_EQ(driver.mode(), hal::FlightMode::kOffboard);
    EXPECT_TRUE(vehicle.stats().offboard_via_handshake);
    EXPECT_EQ(vehicle.parser_counters().crc_errors, 0u);
    EXPECT_EQ(driver.parser_counters().crc_errors, 0u);
    EXPECT_EQ(driver.health().frames_dropped, 0u);
    EXPECT_EQ(uart.bytes_read(), pty.bytes_written());  // every byte, none transformed
}

}  // namespace
}  // namespace kestrel::hil
