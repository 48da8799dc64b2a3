// The autopilot driver's parameters, taken from the run-time parameter set and checked once.
#pragma once

#include <cstdint>

#include "base/status.hpp"
#include "base/time.hpp"
#include "params/params.hpp"

namespace kestrel::link {

enum class AutopilotType : std::uint8_t {
    kPx4 = 0,        // offboard mode, ODOMETRY
    kArduPilot = 1,  // ArduCopter GUIDED, LOCAL_POSITION_NED + ATTITUDE_QUATERNION
};
const char* to_string(AutopilotType type);

struct LinkConfig {
    AutopilotType autopilot = AutopilotType::kPx4;
    std::uint8_t system_id = 1;
    std::uint8_t component_id = 191;  // MAV_COMP_ID_ONBOARD_COMPUTER
    std::uint8_t target_system = 1;
    std::uint8_t target_component = 1;  // MAV_COMP_ID_AUTOPILOT1
    Duration heartbeat_timeout = Duration::from_ms(3500);
    Duration state_timeout = Duration::from_ms(300);
    double state_rate_hz = 100.0;
    Duration stream_rerequest = Duration::from_ms(2000);
    int command_retries = 3;
    Duration command_retry_interval = Duration::from_ms(500);
    Duration mode_confirm_timeout = Duration::from_ms(2500);
    Duration setpoint_timeout = Duration::from_ms(500);
    Duration offboard_prestream = Duration::from_ms(500);
    double guided_takeoff_m = 1.5;
    Duration timesync_interval = Duration::from_ms(1000);
    Duration timesync_max_rtt = Duration::from_ms(50);
    bool signing = false;

    static LinkConfig from_params(const Params& params);
    // kInvalidArgument when a value is outside its domain.
    Status validate() const;
};

}  // namespace kestrel::link
