// Hardware abstraction: the flight controller as the tracker sees it. The MAVLink driver
// implements it over a UART; the simulator implements it directly. Everything here is in
// Kestrel's frames (world ENU, body FLU); conversion to NED/FRD happens inside the driver.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

#include "base/status.hpp"
#include "base/time.hpp"

namespace kestrel::hal {

enum class FlightMode : std::uint8_t {
    kUnknown,
    kManual,    // a pilot flies (any mode that is not Kestrel's)
    kOffboard,  // PX4 offboard / ArduCopter guided: Kestrel's setpoints are flown
    kHold,
    kLand,
};

struct VehicleState {
    Timestamp stamp;                                                  // on Kestrel's clock
    Eigen::Vector3d position = Eigen::Vector3d::Zero();               // world ENU
    Eigen::Vector3d velocity = Eigen::Vector3d::Zero();               // world ENU
    Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // body FLU -> world ENU
    Eigen::Vector3d angular_rate = Eigen::Vector3d::Zero();           // body FLU
    std::uint8_t reset_counter = 0;  // changes when the autopilot's estimator resets
    bool armed = false;
    FlightMode mode = FlightMode::kUnknown;
    double battery_remaining = -1.0;  // share of capacity left, 0..1; below 0: unknown
};

struct Setpoint {
    Timestamp stamp;
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
    Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
    Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();
    double yaw = 0.0;  // ENU: 0 = east, counter-clockwise positive
    double yaw_rate = 0.0;
};

enum class AutopilotCommand : std::uint8_t {
    kArm,
    kDisarm,
    kTakeoff,
    kLand,
    kEnterOffboard,
    kHold
};

struct LinkHealth {
    bool connected = false;  // heartbeats and state arriving within their timeouts
    Timestamp last_heartbeat;
    Timestamp last_state;
    std::uint64_t frames_received = 0;
    std::uint64_t frames_dropped = 0;  // CRC, signature, unknown-flag or sequence losses
};

class AutopilotLink {
  public:
    // The newest vehicle state; false when none arrived since the last call.
    virtual bool poll_state(VehicleState& out) = 0;
    virtual Status send_setpoint(const Setpoint& setpoint) = 0;
    // Takeoff uses `value` as the height above the take-off point in metres.
    virtual Status command(AutopilotCommand command, double value = 0.0) = 0;
    virtual LinkHealth health() const = 0;

  protected:
    ~AutopilotLink() = default;
};

}  // namespace kestrel::hal
