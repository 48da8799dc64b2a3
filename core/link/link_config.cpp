#include "link/link_config.hpp"

#include <cmath>

namespace kestrel::link {
namespace {

std::uint8_t to_id(int value) {
    return static_cast<std::uint8_t>(value < 0 ? 0 : (value > 255 ? 255 : value));
}

}  // namespace

const char* to_string(AutopilotType type) {
    switch (type) {
        case AutopilotType::kPx4:
            return "PX4";
        case AutopilotType::kArduPilot:
            return "ArduPilot";
    }
    return "?";
}

LinkConfig LinkConfig::from_params(const Params& params) {
    LinkConfig c;
    c.autopilot = params.link_autopilot_type == 1 ? AutopilotType::kArduPilot : AutopilotType::kPx4;
    c.system_id = to_id(params.link_system_id);
    c.component_id = to_id(params.link_component_id);
    c.target_system = to_id(params.link_target_system);
    c.target_component = to_id(params.link_target_component);
    c.heartbeat_timeout = Duration::from_seconds(params.link_heartbeat_timeout_s);
    c.state_timeout = Duration::from_seconds(params.link_state_timeout_s);
    c.state_rate_hz = params.link_state_rate_hz;
    c.stream_rerequest = Duration::from_seconds(params.link_stream_rerequest_s);
    c.command_retries = params.link_command_retries;
    c.command_retry_interval = Duration::from_seconds(params.link_command_retry_interval_s);
    c.mode_confirm_timeout = Duration::from_seconds(params.link_mode_confirm_timeout_s);
    c.setpoint_timeout = Duration::from_seconds(params.link_setpoint_timeout_s);
    c.offboard_prestream = Duration::from_seconds(params.link_offboard_prestream_s);
    c.guided_takeoff_m = params.link_guided_takeoff_m;
    c.timesync_interval = Duration::from_seconds(params.link_timesync_interval_s);
    c.timesync_max_rtt = Duration::from_seconds(params.link_timesync_max_rtt_s);
    c.signing = params.link_signing;
    return c;
}

Status LinkConfig::validate() const {
    const auto positive = [](Duration d) { return d > Duration(); };
    const bool ok =
        system_id != 0 && component_id != 0 && target_system != 0 && target_component != 0 &&
        positive(heartbeat_timeout) && positive(state_timeout) && std::isfinite(state_rate_hz) &&
        state_rate_hz >= 1.0 && state_rate_hz <= 1.0e4 && positive(stream_rerequest) &&
        command_retries >= 0 && command_retries <= 100 && positive(command_retry_interval) &&
        positive(mode_confirm_timeout) && positive(setpoint_timeout) &&
        offboard_prestream >= Duration() && std::isfinite(guided_takeoff_m) &&
        guided_takeoff_m >= 0.0 && positive(timesync_interval) && positive(timesync_max_rtt);
    return ok ? Status::kOk : Status::kInvalidArgument;
}

}  // namespace kestrel::link
