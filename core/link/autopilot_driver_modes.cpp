#include "link/autopilot_driver_modes.hpp"

namespace kestrel::link {

hal::FlightMode flight_mode_from_custom_mode(AutopilotType autopilot, std::uint32_t custom_mode) {
    if (autopilot == AutopilotType::kArduPilot) {
        switch (custom_mode) {
            case copter::kGuided:
                return hal::FlightMode::kOffboard;
            case copter::kLoiter:
                return hal::FlightMode::kHold;
            case copter::kLand:
                return hal::FlightMode::kLand;
            default:
                return hal::FlightMode::kManual;
        }
    }
    const auto main_mode = static_cast<std::uint8_t>((custom_mode >> 16) & 0xFF);
    const auto sub_mode = static_cast<std::uint8_t>((custom_mode >> 24) & 0xFF);
    if (main_mode == px4::kMainOffboard) return hal::FlightMode::kOffboard;
    if (main_mode == px4::kMainAuto && sub_mode == px4::kSubAutoLoiter) {
        return hal::FlightMode::kHold;
    }
    if (main_mode == px4::kMainAuto && sub_mode == px4::kSubAutoLand) {
        return hal::FlightMode::kLand;
    }
    return hal::FlightMode::kManual;
}

std::uint32_t custom_mode_for(AutopilotType autopilot, hal::FlightMode mode) {
    const bool copter_modes = autopilot == AutopilotType::kArduPilot;
    switch (mode) {
        case hal::FlightMode::kOffboard:
            return copter_modes ? copter::kGuided : px4::kOffboard;
        case hal::FlightMode::kHold:
            return copter_modes ? copter::kLoiter : px4::kHold;
        case hal::FlightMode::kLand:
            return copter_modes ? copter::kLand : px4::kLand;
        default:
            return copter_modes ? copter::kStabilize : px4_custom_mode(px4::kMainPosctl, 0);
    }
}

bool is_local_ned_frame(std::uint8_t mav_frame) {
    return mav_frame == mav::kFrameLocalNed || mav_frame == mav::kFrameLocalFrd ||
           mav_frame == mav::kFrameMocapNed || mav_frame == mav::kFrameVisionNed ||
           mav_frame == mav::kFrameEstimNed;
}

OdometryVelocityFrame odometry_velocity_frame(std::uint8_t child_frame_id) {
    if (child_frame_id == mav::kFrameBodyFrd) return OdometryVelocityFrame::kBodyFrd;
    if (is_local_ned_frame(child_frame_id)) return OdometryVelocityFrame::kLocalNed;
    return OdometryVelocityFrame::kUnsupported;
}

}  // namespace kestrel::link
