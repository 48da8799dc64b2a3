// Run-time parameters of core/link (the autopilot driver): X(type, name, default, min, max,
// description), see param_list.hpp. Names start with "link_".
#pragma once

#define KESTREL_LINK_PARAMS(X)                                                                     \
    X(int, link_autopilot_type, 0, 0, 1,                                                           \
      "0: PX4 (offboard, ODOMETRY), 1: ArduPilot (GUIDED, LOCAL_POSITION_NED + ATTITUDE_QUAT.)")   \
    X(int, link_system_id, 1, 1, 255, "our MAVLink system id (the vehicle's, as the autopilot)")   \
    X(int, link_component_id, 191, 1, 255, "our component id (191: MAV_COMP_ID_ONBOARD_COMPUTER)") \
    X(int, link_target_system, 1, 1, 255, "the autopilot's system id")                             \
    X(int, link_target_component, 1, 1, 255, "the autopilot's component id (1: AUTOPILOT1)")       \
    X(double, link_heartbeat_timeout_s, 3.5, 1.0, 30.0,                                            \
      "no autopilot HEARTBEAT for this long: link lost")                                           \
    X(double, link_state_timeout_s, 0.3, 0.02, 10.0,                                               \
      "no vehicle state for this long: link lost (the tracker holds)")                             \
    X(double, link_state_rate_hz, 100.0, 50.0, 500.0,                                              \
      "requested ODOMETRY (or LOCAL_POSITION_NED + ATTITUDE_QUATERNION) rate")                     \
    X(double, link_stream_rerequest_s, 2.0, 0.2, 60.0,                                             \
      "heartbeats but no state for this long: request the streams again")                          \
    X(int, link_command_retries, 3, 0, 10, "COMMAND_LONG resends without an answer")               \
    X(double, link_command_retry_interval_s, 0.5, 0.05, 5.0, "wait for COMMAND_ACK per attempt")   \
    X(double, link_mode_confirm_timeout_s, 2.5, 0.5, 10.0,                                         \
      "accepted mode change not seen in a HEARTBEAT for this long: resend (or fail)")              \
    X(double, link_setpoint_timeout_s, 0.5, 0.05, 5.0,                                             \
      "setpoint stream counts as flowing while the last setpoint is younger than this")            \
    X(double, link_offboard_prestream_s, 0.5, 0.0, 5.0,                                            \
      "stream setpoints this long before asking PX4 for offboard")                                 \
    X(double, link_guided_takeoff_m, 1.5, 0.0, 20.0,                                               \
      "ArduPilot: NAV_TAKEOFF height sent once per arming when GUIDED is confirmed (0: never)")    \
    X(double, link_timesync_interval_s, 1.0, 0.1, 60.0, "TIMESYNC request period")                 \
    X(double, link_timesync_max_rtt_s, 0.05, 0.001, 1.0,                                           \
      "TIMESYNC answers with a longer round trip are ignored")                                     \
    X(bool, link_signing, false, 0, 1, "sign outgoing frames and require signed incoming ones")
