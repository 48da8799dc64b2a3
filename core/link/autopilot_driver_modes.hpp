// MAVLink numbers the autopilot driver uses (common.xml enums, PX4 and ArduCopter custom modes)
// and the mapping of a HEARTBEAT's custom_mode onto hal::FlightMode.
#pragma once

#include <cstdint>

#include "hal/autopilot_link.hpp"
#include "link/link_config.hpp"

namespace kestrel::link {

namespace mav {
// MAV_CMD
constexpr std::uint16_t kCmdNavLand = 21;
constexpr std::uint16_t kCmdNavTakeoff = 22;
constexpr std::uint16_t kCmdDoSetMode = 176;
constexpr std::uint16_t kCmdComponentArmDisarm = 400;
constexpr std::uint16_t kCmdSetMessageInterval = 511;
// MAV_RESULT
constexpr std::uint8_t kResultAccepted = 0;
constexpr std::uint8_t kResultTemporarilyRejected = 1;
constexpr std::uint8_t kResultDenied = 2;
constexpr std::uint8_t kResultUnsupported = 3;
constexpr std::uint8_t kResultFailed = 4;
constexpr std::uint8_t kResultInProgress = 5;
// MAV_MODE_FLAG, MAV_TYPE, MAV_AUTOPILOT, MAV_STATE
constexpr std::uint8_t kModeFlagCustomModeEnabled = 0x01;
constexpr std::uint8_t kModeFlagSafetyArmed = 0x80;
constexpr std::uint8_t kTypeQuadrotor = 2;
constexpr std::uint8_t kTypeOnboardController = 18;
constexpr std::uint8_t kAutopilotArduPilotMega = 3;
constexpr std::uint8_t kAutopilotInvalid = 8;
constexpr std::uint8_t kAutopilotPx4 = 12;
constexpr std::uint8_t kStateStandby = 3;
constexpr std::uint8_t kStateActive = 4;
// MAV_FRAME
constexpr std::uint8_t kFrameLocalNed = 1;
constexpr std::uint8_t kFrameBodyFrd = 12;
constexpr std::uint8_t kFrameMocapNed = 14;
constexpr std::uint8_t kFrameVisionNed = 16;
constexpr std::uint8_t kFrameEstimNed = 18;
constexpr std::uint8_t kFrameLocalFrd = 20;
// MAV_SEVERITY
constexpr std::uint8_t kSeverityError = 3;
constexpr std::uint8_t kSeverityWarning = 4;
constexpr std::uint8_t kSeverityNotice = 5;
constexpr std::uint8_t kSeverityInfo = 6;
// SET_POSITION_TARGET_LOCAL_NED.type_mask: position, velocity, acceleration and yaw; no yaw rate.
constexpr std::uint16_t kTypeMaskIgnoreYawRate = 0x0800;
}  // namespace mav

// PX4 packs custom_mode as main mode << 16 | sub mode << 24.
constexpr std::uint32_t px4_custom_mode(std::uint8_t main_mode, std::uint8_t sub_mode) {
    return (std::uint32_t{main_mode} << 16) | (std::uint32_t{sub_mode} << 24);
}
namespace px4 {
constexpr std::uint8_t kMainPosctl = 3;
constexpr std::uint8_t kMainAuto = 4;
constexpr std::uint8_t kMainOffboard = 6;
constexpr std::uint8_t kSubAutoTakeoff = 2;
constexpr std::uint8_t kSubAutoLoiter = 3;
constexpr std::uint8_t kSubAutoLand = 6;
constexpr std::uint32_t kOffboard = px4_custom_mode(kMainOffboard, 0);       // 0x00060000
constexpr std::uint32_t kHold = px4_custom_mode(kMainAuto, kSubAutoLoiter);  // 0x03040000
constexpr std::uint32_t kLand = px4_custom_mode(kMainAuto, kSubAutoLand);    // 0x06040000
}  // namespace px4
namespace copter {  // ArduCopter custom_mode numbers
constexpr std::uint32_t kStabilize = 0;
constexpr std::uint32_t kGuided = 4;
constexpr std::uint32_t kLoiter = 5;
constexpr std::uint32_t kLand = 9;
}  // namespace copter

// Offboard / guided -> kOffboard, hold / loiter -> kHold, land -> kLand, anything else -> kManual.
hal::FlightMode flight_mode_from_custom_mode(AutopilotType autopilot, std::uint32_t custom_mode);
// The custom_mode a HEARTBEAT shows once the autopilot is in `mode` (kOffboard, kHold, kLand).
std::uint32_t custom_mode_for(AutopilotType autopilot, hal::FlightMode mode);

// The velocity frames ODOMETRY may use; frame_id and child_frame_id decide (never the version).
enum class OdometryVelocityFrame : std::uint8_t { kLocalNed, kBodyFrd, kUnsupported };
bool is_local_ned_frame(std::uint8_t mav_frame);
OdometryVelocityFrame odometry_velocity_frame(std::uint8_t child_frame_id);

}  // namespace kestrel::link
