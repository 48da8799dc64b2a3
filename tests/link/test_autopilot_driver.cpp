// The autopilot driver against a scripted fake flight controller over a fake UART.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "alloc_guard.hpp"
#include "fake_autopilot.hpp"
#include "hal/clock.hpp"
#include "hal/fakes.hpp"
#include "link/autopilot_driver.hpp"
#include "link/frames.hpp"
#include "link/link_config.hpp"
#include "link_test_support.hpp"
#include "math/constants.hpp"

namespace kestrel::link {
namespace {

using hal::AutopilotCommand;
using hal::FlightMode;
constexpr std::size_t kUartBytes = 16384;
constexpr Duration kTick = Duration::from_ms(5);  // the 200 Hz link task
using kestrel::math::kPi;

struct Rig {
    explicit Rig(AutopilotType type = AutopilotType::kPx4,
                 Timestamp boot = Timestamp::from_seconds(-123.456))
        : Rig(make_config(type), boot) {}
    Rig(const LinkConfig& link_config, Timestamp boot)
        : config(link_config),
          clock(Timestamp::from_seconds(10.0)),
          driver(uart, clock, config),
          autopilot(uart, link_config.autopilot, boot) {}

    static LinkConfig make_config(AutopilotType type) {
        LinkConfig c;
        c.autopilot = type;
        return c;
    }

    // Advances in link ticks; streams hover setpoints at 50 Hz when asked.
    void run(Duration span, bool stream = false) {
        const Timestamp end = clock.now() + span;
        while (clock.now() < end) {
            clock.advance(kTick);
            autopilot.step(clock.now());
            if (stream && (++tick % 4) == 0) (void)driver.send_setpoint(setpoint);
            driver.service(clock.now());
        }
    }
    void connect() {
        run(Duration::from_ms(1500));
        ASSERT_TRUE(driver.health().connected);
    }
    void enter_offboard() {
        run(Duration::from_ms(600), true);
        ASSERT_EQ(driver.command(AutopilotCommand::kEnterOffboard), Status::kOk);
        run(Duration::from_ms(2500), true);
        ASSERT_EQ(driver.mode(), FlightMode::kOffboard);
    }

    LinkConfig config;
    hal::ManualClock clock;
    hal::FakeUart<kUartBytes> uart;
    AutopilotDriver driver;
    test::FakeAutopilot<kUartBytes> autopilot;
    hal::Setpoint setpoint;
    int tick = 0;
};

TEST(AutopilotDriver, ConfigFromDefaultParamsEqualsStructDefaults) {
    const LinkConfig a = LinkConfig::from_params(Params{});
    const LinkConfig b;
    EXPECT_EQ(a.autopilot, b.autopilot);
    EXPECT_EQ(a.system_id, b.system_id);
    EXPECT_EQ(a.component_id, b.component_id);
    EXPECT_EQ(a.heartbeat_timeout, b.heartbeat_timeout);
    EXPECT_EQ(a.state_timeout, b.state_timeout);
    EXPECT_EQ(a.state_rate_hz, b.state_rate_hz);
    EXPECT_EQ(a.command_retries, b.command_retries);
    EXPECT_EQ(a.command_retry_interval, b.command_retry_interval);
    EXPECT_EQ(a.mode_confirm_timeout, b.mode_confirm_timeout);
    EXPECT_EQ(a.offboard_prestream, b.offboard_prestream);
    EXPECT_EQ(a.guided_takeoff_m, b.guided_takeoff_m);
    EXPECT_EQ(a.timesync_max_rtt, b.timesync_max_rtt);
    EXPECT_EQ(a.signing, b.signing);
    EXPECT_EQ(a.validate(), Status::kOk);
    LinkConfig bad;
    bad.state_rate_hz = std::nan("");
    EXPECT_EQ(bad.validate(), Status::kInvalidArgument);
}

TEST(AutopilotDriver, FirstHeartbeatIsTheGoldenOnboardControllerFrame) {
    hal::ManualClock clock;
    hal::FakeUart<4096> uart;
    AutopilotDriver driver(uart, clock, LinkConfig{});
    driver.service(clock.now());
    std::uint8_t out[64];
    const std::size_t n = uart.drain(out, sizeof out);
    const std::vector<std::uint8_t> golden{0xFD, 0x09, 0x00, 0x00, 0x00, 0x01, 0xBF,
                                           0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
                                           0x12, 0x08, 0x00, 0x04, 0x03, 0xAE, 0xC6};
    EXPECT_EQ(std::vector<std::uint8_t>(out, out + n), golden);
    // One per second, not per tick.
    for (int i = 0; i < 199; ++i) {
        clock.advance(kTick);
        driver.service(clock.now());
    }
    EXPECT_EQ(driver.counters().heartbeats_sent, 1U);
    clock.advance(kTick);
    driver.service(clock.now());
    EXPECT_EQ(driver.counters().heartbeats_sent, 2U);
}

TEST(AutopilotDriver, HandshakeRequestsOdometryAndConnects) {
    Rig rig;
    EXPECT_FALSE(rig.driver.health().connected);
    rig.connect();
    EXPECT_EQ(rig.autopilot.odometry_interval_us, 10000);  // 100 Hz (>= 50 Hz)
    EXPECT_EQ(rig.autopilot.driver_sysid, 1);
    EXPECT_EQ(rig.autopilot.driver_compid, 191);
    EXPECT_EQ(rig.autopilot.driver_heartbeat.type, mav::kTypeOnboardController);
    EXPECT_GE(rig.autopilot.driver_heartbeats, 1);
    hal::VehicleState s;
    EXPECT_TRUE(rig.driver.poll_state(s));
    EXPECT_FALSE(rig.driver.poll_state(s));  // nothing new since
    EXPECT_EQ(s.mode, FlightMode::kManual);
    EXPECT_FALSE(s.armed);
    EXPECT_GT(rig.driver.health().frames_received, 100U);
    EXPECT_EQ(rig.driver.health().frames_dropped, 0U);
}

TEST(AutopilotDriver, OffboardNeedsTheStreamFirstAndAHeartbeatToConfirm) {
    Rig rig;
    rig.connect();
    rig.run(Duration::from_ms(100), true);  // stream just started: request waits
    ASSERT_EQ(rig.driver.command(AutopilotCommand::kEnterOffboard), Status::kOk);
    rig.run(Duration::from_ms(200), true);
    EXPECT_EQ(rig.autopilot.commands_with_id(mav::kCmdDoSetMode), 0);
    EXPECT_EQ(rig.driver.outcome(AutopilotCommand::kEnterOffboard), CommandOutcome::kPending);
    rig.run(Duration::from_ms(2500), true);
    // At 50 Hz, 0.5 s of prestream is about 25 setpoints before the request.
    EXPECT_GE(rig.autopilot.setpoints_before_offboard_request, 20);
    EXPECT_EQ(rig.autopilot.custom_mode(), 0x00060000U);
    EXPECT_EQ(rig.driver.custom_mode(), 0x00060000U);
    EXPECT_EQ(rig.driver.mode(), FlightMode::kOffboard);
    EXPECT_EQ(rig.driver.outcome(AutopilotCommand::kEnterOffboard), CommandOutcome::kAccepted);
    const CommandLong& c = rig.autopilot.commands.back();
    EXPECT_EQ(c.command, mav::kCmdDoSetMode);
    EXPECT_EQ(c.param[0], 1.0F);
    EXPECT_EQ(c.param[1], 6.0F);
    EXPECT_EQ(c.target_system, 1);
    EXPECT_EQ(c.target_component, 1);
    hal::VehicleState s;
    ASSERT_TRUE(rig.driver.poll_state(s));
    EXPECT_EQ(s.mode, FlightMode::kOffboard);
}

TEST(AutopilotDriver, AnAckWithoutTheModeInTheHeartbeatIsNotOffboard) {
    Rig rig;
    rig.connect();
    rig.autopilot.set_ack_without_mode_change(true);
    rig.run(Duration::from_ms(600), true);
    ASSERT_EQ(rig.driver.command(AutopilotCommand::kEnterOffboard), Status::kOk);
    rig.run(Duration::from_seconds(12.0), true);
    EXPECT_NE(rig.driver.mode(), FlightMode::kOffboard);
    EXPECT_EQ(rig.driver.outcome(AutopilotCommand::kEnterOffboard), CommandOutcome::kTimedOut);
    // One request plus the bounded retries, then it gives up.
    EXPECT_EQ(rig.autopilot.commands_with_id(mav::kCmdDoSetMode), 1 + rig.config.command_retries);
}

TEST(AutopilotDriver, OffboardIsRefusedWithoutASetpointStream) {
    LinkConfig config;
    config.setpoint_timeout = Duration::from_ms(200);
    Rig rig(config, Timestamp());
    rig.connect();
    EXPECT_EQ(rig.driver.command(AutopilotCommand::kEnterOffboard), Status::kNotReady);
    EXPECT_EQ(rig.driver.outcome(AutopilotCommand::kEnterOffboard), CommandOutcome::kRefused);
    rig.run(Duration::from_seconds(2.0));
    EXPECT_EQ(rig.autopilot.commands_with_id(mav::kCmdDoSetMode), 0);
    EXPECT_NE(rig.driver.mode(), FlightMode::kOffboard);
    ASSERT_FALSE(rig.autopilot.status_texts.empty());
    EXPECT_NE(rig.autopilot.status_texts.back().find("offboard refused"), std::string::npos);
    // A stream that stops before the prestream is over cancels the request.
    rig.run(Duration::from_ms(100), true);
    ASSERT_EQ(rig.driver.command(AutopilotCommand::kEnterOffboard), Status::kOk);
    rig.run(Duration::from_seconds(1.0));
    EXPECT_EQ(rig.driver.outcome(AutopilotCommand::kEnterOffboard), CommandOutcome::kRefused);
    EXPECT_EQ(rig.autopilot.commands_with_id(mav::kCmdDoSetMode), 0);
}

TEST(AutopilotDriver, PilotOverrideIsReportedAsManual) {
    Rig rig;
    rig.connect();
    rig.enter_offboard();
    rig.autopilot.pilot_set_mode(px4_custom_mode(px4::kMainPosctl, 0));
    rig.run(Duration::from_ms(1500), true);
    EXPECT_EQ(rig.driver.mode(), FlightMode::kManual);
    EXPECT_EQ(rig.driver.counters().overrides, 1U);
    hal::VehicleState s;
    ASSERT_TRUE(rig.driver.poll_state(s));
    EXPECT_EQ(s.mode, FlightMode::kManual);
    ASSERT_FALSE(rig.autopilot.status_texts.empty());
    EXPECT_NE(rig.autopilot.status_texts.back().find("override"), std::string::npos);
}

TEST(AutopilotDriver, StoppingTheStreamDropsPx4OutOfOffboardIntoHold) {
    Rig rig;
    rig.connect();
    rig.enter_offboard();
    rig.run(Duration::from_seconds(3.0), false);
    EXPECT_EQ(rig.driver.mode(), FlightMode::kHold);
    EXPECT_EQ(rig.driver.counters().overrides, 1U);
}

TEST(AutopilotDriver, HoldLandArmAndDisarm) {
    Rig rig;
    rig.connect();
    ASSERT_EQ(rig.driver.command(AutopilotCommand::kArm), Status::kOk);
    rig.run(Duration::from_seconds(1.5));
    EXPECT_TRUE(rig.autopilot.armed());
    EXPECT_TRUE(rig.driver.armed());
    EXPECT_EQ(rig.driver.outcome(AutopilotCommand::kArm), CommandOutcome::kAccepted);
    ASSERT_EQ(rig.driver.command(AutopilotCommand::kHold), Status::kOk);
    rig.run(Duration::from_seconds(1.5));
    EXPECT_EQ(rig.driver.custom_mode(), 0x03040000U);
    EXPECT_EQ(rig.driver.mode(), FlightMode::kHold);
    const CommandLong& hold = rig.autopilot.commands.back();
    EXPECT_EQ(hold.command, mav::kCmdDoSetMode);
    EXPECT_EQ(hold.param[0], 1.0F);
    EXPECT_EQ(hold.param[1], 4.0F);
    EXPECT_EQ(hold.param[2], 3.0F);
    ASSERT_EQ(rig.driver.command(AutopilotCommand::kLand), Status::kOk);
    rig.run(Duration::from_seconds(1.5));
    EXPECT_EQ(rig.autopilot.commands.back().command, mav::kCmdNavLand);
    EXPECT_EQ(rig.driver.mode(), FlightMode::kLand);
    ASSERT_EQ(rig.driver.command(AutopilotCommand::kDisarm), Status::kOk);
    rig.run(Duration::from_seconds(1.5));
    EXPECT_FALSE(rig.driver.armed());
    EXPECT_EQ(rig.driver.outcome(AutopilotCommand::kDisarm), CommandOutcome::kAccepted);
}

TEST(AutopilotDriver, CommandsAreRetriedABoundedNumberOfTimes) {
    Rig rig;
    rig.connect();
    rig.autopilot.drop_commands(2);
    ASSERT_EQ(rig.driver.command(AutopilotCommand::kArm), Status::kOk);
    rig.run(Duration::from_seconds(3.0));
    EXPECT_TRUE(rig.driver.armed());
    EXPECT_EQ(rig.autopilot.commands_with_id(mav::kCmdComponentArmDisarm), 3);
    EXPECT_EQ(rig.driver.counters().command_retries, 2U);
    // Retransmissions carry an increasing confirmation number.
    EXPECT_EQ(rig.autopilot.commands.back().confirmation, 2);

    rig.autopilot.drop_commands(1000);
    ASSERT_EQ(rig.driver.command(AutopilotCommand::kDisarm), Status::kOk);
    rig.run(Duration::from_seconds(5.0));
    EXPECT_EQ(rig.driver.outcome(AutopilotCommand::kDisarm), CommandOutcome::kTimedOut);
    EXPECT_EQ(rig.autopilot.commands_with_id(mav::kCmdComponentArmDisarm),
              3 + 1 + rig.config.command_retries);
    EXPECT_TRUE(rig.driver.armed());
}

TEST(AutopilotDriver, LinkLossIsDetectedAndRecovers) {
    Rig rig;
    rig.connect();
    rig.autopilot.set_silent(true);
    rig.run(Duration::from_ms(400));
    EXPECT_FALSE(rig.driver.health().connected);  // state timeout (0.3 s)
    EXPECT_EQ(rig.driver.counters().link_losses, 1U);
    rig.run(Duration::from_seconds(4.0));
    EXPECT_FALSE(rig.driver.health().connected);
    const std::uint64_t requests = rig.driver.counters().stream_requests;
    rig.autopilot.set_silent(false);
    rig.run(Duration::from_seconds(1.0));
    EXPECT_TRUE(rig.driver.health().connected);
    EXPECT_EQ(rig.driver.counters().link_recoveries, 1U);
    EXPECT_GT(rig.driver.counters().stream_requests, requests);  // re-handshake
    EXPECT_EQ(rig.driver.command(AutopilotCommand::kArm), Status::kOk);
    // While lost, commands are refused rather than queued.
    rig.autopilot.set_silent(true);
    rig.run(Duration::from_ms(400));
    EXPECT_EQ(rig.driver.command(AutopilotCommand::kHold), Status::kNotReady);
}

TEST(AutopilotDriver, SurvivesAnAutopilotReboot) {
    Rig rig;
    rig.connect();
    rig.enter_offboard();
    rig.autopilot.set_silent(true);
    rig.run(Duration::from_seconds(5.0), true);
    EXPECT_FALSE(rig.driver.health().connected);
    rig.autopilot.reboot();  // sequence back to 0, streams off, boot clock from 0
    rig.autopilot.set_silent(false);
    rig.run(Duration::from_seconds(3.0), true);
    EXPECT_TRUE(rig.driver.health().connected);
    EXPECT_EQ(rig.autopilot.odometry_interval_us, 10000);  // requested again
    EXPECT_EQ(rig.driver.mode(), FlightMode::kManual);
    // Stamps are remapped onto Kestrel's clock with the new boot time.
    hal::VehicleState s;
    ASSERT_TRUE(rig.driver.poll_state(s));
    EXPECT_LE(s.stamp, rig.clock.now());
    EXPECT_GE(s.stamp, rig.clock.now() - Duration::from_ms(20));
    const double expected_offset = rig.autopilot.boot_us() * 1e-6 - rig.clock.now().seconds();
    EXPECT_NEAR(rig.driver.autopilot_clock_offset().seconds(), expected_offset, 0.005);
}

TEST(AutopilotDriver, AnInstantRebootIsDetectedFromTheBootClock) {
    Rig rig;
    rig.connect();
    rig.autopilot.reboot();
    rig.run(Duration::from_seconds(4.0));
    EXPECT_GE(rig.driver.counters().reboots_detected, 1U);
    EXPECT_TRUE(rig.driver.health().connected);
    EXPECT_EQ(rig.autopilot.odometry_interval_us, 10000);
    hal::VehicleState s;
    ASSERT_TRUE(rig.driver.poll_state(s));
    EXPECT_GE(s.stamp, rig.clock.now() - Duration::from_ms(20));
}

TEST(AutopilotDriver, TimesyncMapsAutopilotTimeOntoTheLocalClock) {
    Rig rig;  // autopilot booted 123.456 s before local time 0
    rig.run(Duration::from_seconds(3.0));
    ASSERT_TRUE(rig.driver.timesync_valid());
    // One tick of one-way delay: the estimate is off by half the round trip at most.
    EXPECT_NEAR(rig.driver.autopilot_clock_offset().seconds(), 123.456, 0.003);
    hal::VehicleState s;
    ASSERT_TRUE(rig.driver.poll_state(s));
    // The odometry was stamped one tick before the driver read it.
    EXPECT_NEAR((rig.clock.now() - s.stamp).seconds(), 0.005, 0.003);
    EXPECT_GT(rig.driver.counters().timesync_samples, 1U);
}

void expect_near(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double tol = 1e-5) {
    EXPECT_TRUE((a - b).norm() < tol) << a.transpose() << " vs " << b.transpose();
}

void check_odometry_conversion(std::uint8_t child_frame) {
    Rig rig;
    rig.autopilot.odometry_child_frame = child_frame;
    rig.autopilot.position_ned = {1.0, 2.0, -3.0};
    rig.autopilot.velocity_ned = {1.0, 0.5, -0.2};
    // Facing east (NED yaw +90 deg) with a little pitch up: a general attitude.
    rig.autopilot.q_ned_frd = Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitZ()) *
                              Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY());
    rig.autopilot.rates_frd = {0.1, -0.2, 0.3};
    rig.connect();
    hal::VehicleState s;
    ASSERT_TRUE(rig.driver.poll_state(s));
    expect_near(s.position, {2.0, 1.0, 3.0});
    expect_near(s.velocity, {0.5, 1.0, 0.2});
    expect_near(s.angular_rate, {0.1, 0.2, -0.3});
    // Body x (forward) points east, nose 0.2 rad up.
    expect_near(s.orientation * Eigen::Vector3d::UnitX(), {std::cos(0.2), 0.0, std::sin(0.2)});
}

TEST(AutopilotDriver, OdometryWithBodyFrdVelocityOlderPx4) {
    check_odometry_conversion(mav::kFrameBodyFrd);
}
TEST(AutopilotDriver, OdometryWithLocalNedVelocityNewerPx4) {
    check_odometry_conversion(mav::kFrameLocalNed);
}

TEST(AutopilotDriver, EstimatorResetIsTrackedAndUnsupportedFramesRejected) {
    Rig rig;
    rig.connect();
    hal::VehicleState s;
    ASSERT_TRUE(rig.driver.poll_state(s));
    const std::uint8_t before = s.reset_counter;
    rig.autopilot.estimator_reset();
    rig.run(Duration::from_ms(100));
    ASSERT_TRUE(rig.driver.poll_state(s));
    EXPECT_EQ(s.reset_counter, static_cast<std::uint8_t>(before + 1));
    EXPECT_EQ(rig.driver.counters().estimator_resets, 1U);
    rig.autopilot.odometry_child_frame = 99;  // not a frame the driver knows
    rig.run(Duration::from_ms(500));
    EXPECT_FALSE(rig.driver.health().connected);
    EXPECT_GT(rig.driver.counters().states_rejected, 10U);
}

TEST(AutopilotDriver, ArduPilotGuidedTakeoffPath) {
    Rig rig(AutopilotType::kArduPilot);
    rig.connect();
    EXPECT_EQ(rig.autopilot.position_interval_us, 10000);
    EXPECT_EQ(rig.autopilot.attitude_interval_us, 10000);
    EXPECT_EQ(rig.autopilot.odometry_interval_us, 0);
    EXPECT_EQ(rig.driver.command(AutopilotCommand::kTakeoff, 2.0), Status::kNotReady);  // disarmed
    ASSERT_EQ(rig.driver.command(AutopilotCommand::kArm), Status::kOk);
    rig.run(Duration::from_seconds(1.5), true);
    ASSERT_TRUE(rig.driver.armed());
    ASSERT_EQ(rig.driver.command(AutopilotCommand::kEnterOffboard), Status::kOk);
    rig.run(Duration::from_seconds(3.0), true);
    EXPECT_EQ(rig.autopilot.custom_mode(), copter::kGuided);
    EXPECT_EQ(rig.driver.mode(), FlightMode::kOffboard);
    // NAV_TAKEOFF after arming, once GUIDED is confirmed, at link_guided_takeoff_m.
    EXPECT_EQ(rig.autopilot.commands_with_id(mav::kCmdNavTakeoff), 1);
    EXPECT_FLOAT_EQ(rig.autopilot.takeoff_height, 1.5F);
    EXPECT_EQ(rig.driver.outcome(AutopilotCommand::kTakeoff), CommandOutcome::kAccepted);
    // An explicit take-off passes its height.
    ASSERT_EQ(rig.driver.command(AutopilotCommand::kTakeoff, 2.5), Status::kOk);
    rig.run(Duration::from_seconds(1.0), true);
    EXPECT_FLOAT_EQ(rig.autopilot.takeoff_height, 2.5F);
    hal::VehicleState s;
    ASSERT_TRUE(rig.driver.poll_state(s));
    EXPECT_EQ(s.mode, FlightMode::kOffboard);
    ASSERT_EQ(rig.driver.command(AutopilotCommand::kHold), Status::kOk);
    rig.run(Duration::from_seconds(1.5), true);
    EXPECT_EQ(rig.autopilot.custom_mode(), copter::kLoiter);
    EXPECT_EQ(rig.driver.mode(), FlightMode::kHold);
}

TEST(AutopilotDriver, SetpointsGoOutInLocalNed) {
    hal::ManualClock clock(Timestamp::from_seconds(2.0));
    hal::FakeUart<4096> uart;
    AutopilotDriver driver(uart, clock, LinkConfig{});
    hal::Setpoint sp;
    sp.position = {1.0, 2.0, 3.0};
    sp.velocity = {4.0, 5.0, 6.0};
    sp.acceleration = {7.0, 8.0, 9.0};
    sp.yaw = 0.0;  // east
    sp.yaw_rate = 0.5;
    EXPECT_EQ(driver.send_setpoint(sp), Status::kNotReady);  // written, but no link yet
    std::uint8_t out[512];
    const std::size_t n = uart.drain(out, sizeof out);
    test::Collector collector;
    FrameParser<4> parser;
    parser.parse(out, n, collector);
    ASSERT_EQ(collector.frames.size(), 1U);
    const Frame& f = collector.frames[0].frame;
    EXPECT_EQ(f.sysid, 1);
    EXPECT_EQ(f.compid, 191);
    ASSERT_TRUE(f.is<SetPositionTargetLocalNed>());
    const SetPositionTargetLocalNed m = f.as<SetPositionTargetLocalNed>();
    EXPECT_EQ(m.target_system, 1);
    EXPECT_EQ(m.target_component, 1);
    EXPECT_EQ(m.setpoint.coordinate_frame, 1);
    EXPECT_EQ(m.setpoint.type_mask, 0x0800);
    EXPECT_EQ(m.setpoint.time_boot_ms, 2000U);
    EXPECT_FLOAT_EQ(m.setpoint.x, 2.0F);
    EXPECT_FLOAT_EQ(m.setpoint.y, 1.0F);
    EXPECT_FLOAT_EQ(m.setpoint.z, -3.0F);
    EXPECT_FLOAT_EQ(m.setpoint.vx, 5.0F);
    EXPECT_FLOAT_EQ(m.setpoint.vy, 4.0F);
    EXPECT_FLOAT_EQ(m.setpoint.vz, -6.0F);
    EXPECT_FLOAT_EQ(m.setpoint.afx, 8.0F);
    EXPECT_FLOAT_EQ(m.setpoint.afy, 7.0F);
    EXPECT_FLOAT_EQ(m.setpoint.afz, -9.0F);
    EXPECT_NEAR(m.setpoint.yaw, kPi / 2, 1e-6);  // NED: east is +90 deg
    EXPECT_FLOAT_EQ(m.setpoint.yaw_rate, -0.5F);
    sp.position.x() = std::nan("");
    EXPECT_EQ(driver.send_setpoint(sp), Status::kNotFinite);
    EXPECT_EQ(uart.drain(out, sizeof out), 0U);
}

TEST(AutopilotDriver, StatusTextReachesTheAutopilot) {
    Rig rig;
    rig.connect();
    EXPECT_EQ(rig.driver.send_status_text(mav::kSeverityNotice, "Kestrel: tracking"), Status::kOk);
    EXPECT_EQ(rig.driver.send_status_text(9, "bad severity"), Status::kInvalidArgument);
    rig.run(Duration::from_ms(20));
    ASSERT_FALSE(rig.autopilot.status_texts.empty());
    EXPECT_EQ(rig.autopilot.status_texts.back(), "Kestrel: tracking");
}

TEST(AutopilotDriver, ServiceAndSetpointsNeverTouchTheHeap) {
    Rig rig;
    rig.connect();
    rig.run(Duration::from_ms(600), true);
    (void)rig.driver.command(AutopilotCommand::kEnterOffboard);
    hal::VehicleState s;
    for (int i = 0; i < 4000; ++i) {
        rig.clock.advance(kTick);
        rig.autopilot.step(rig.clock.now());  // the fake may allocate; the driver may not
        kestrel::test::NoHeapScope guard("driver service/send_setpoint/poll_state");
        rig.setpoint.position.x() = 0.001 * i;
        (void)rig.driver.send_setpoint(rig.setpoint);
        rig.driver.service(rig.clock.now());
        (void)rig.driver.poll_state(s);
        (void)rig.driver.health();
        if (i == 2000) (void)rig.driver.command(AutopilotCommand::kHold);
    }
    EXPECT_EQ(rig.driver.mode(), FlightMode::kHold);
    EXPECT_EQ(rig.driver.counters().tx_overflows, 0U);
}

}  // namespace
}  // namespace kestrel::link
