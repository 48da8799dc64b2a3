// Simulated quadrotor, translational dynamics in world ENU, and the autopilot's tracking
// controller that flies it (the part of a PX4 flight controller the tracker talks to).
//
// Model: the thrust acceleration f (thrust / mass, world frame) follows the controller's
// command through a first-order lag (the attitude and motor response), then
//   dv/dt = f - g z - k1 v - k2 |v| v,   dp/dt = v,
// integrated by RK4 on a fixed step with the command held over the step. The command is
// limited in tilt and thrust before the lag; the lag keeps f inside those (convex) limits.
// Controller (PX4-like cascade): v_sp = Kp (p_sp - p) + v_ff, limited to v_max;
// a_sp = Kv (v_sp - v) + Ki integral + a_ff - drag(v_ff), limited to a_max; f_cmd = a_sp + g z with
// vertical priority in the thrust / tilt limits and conditional integration against windup.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

#include "base/time.hpp"

namespace kestrel::sim {

struct VehicleParams {
    // Plant.
    double gravity = 9.81;
    double attitude_time_constant_s = 0.05;  // lag of the thrust vector behind the command
    double drag_linear = 0.08;               // 1/s
    double drag_quadratic = 0.01;            // 1/m
    double max_tilt_rad = 35.0 * 3.14159265358979323846 / 180.0;
    double thrust_to_weight = 2.0;            // maximum thrust acceleration in g
    double min_thrust_fraction = 0.1;         // minimum thrust acceleration in g while armed
    double ground_z = 0.0;                    // the ground plane
    Duration step = Duration::from_us(2500);  // 400 Hz
    // Controller (gains per axis group, PX4 defaults MPC_XY_P, MPC_XY_VEL_P_ACC, ...).
    double position_gain_xy = 0.95;  // 1/s
    double position_gain_z = 1.0;
    double velocity_gain_xy = 1.8;  // 1/s
    double velocity_gain_z = 4.0;
    double velocity_integral_xy = 0.4;  // 1/s^2
    double velocity_integral_z = 2.0;
    double integral_limit = 3.0;  // m/s^2, per axis
    double v_max_xy = 6.0;        // m/s, horizontal velocity setpoint limit
    double v_max_up = 3.0;
    double v_max_down = 2.0;
    double a_max_xy = 8.0;  // m/s^2, horizontal acceleration setpoint limit (tilt may bind first)
    double a_max_z = 6.0;
    // Share of the drag model (at the setpoint velocity) the controller feeds forward: 1 is an
    // autopilot that knows its drag, 0 plain PX4 (the velocity integrator catches up slowly).
    double drag_feedforward = 1.0;
    double yaw_gain = 2.8;      // 1/s
    double max_yaw_rate = 3.0;  // rad/s
};

// What the controller tracks. With z_velocity_only the height is not held: z follows
// velocity.z (takeoff / landing style).
struct TrackingSetpoint {
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
    Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
    Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();
    double yaw = 0.0;
    double yaw_rate = 0.0;
    bool z_velocity_only = false;
};

class Vehicle {
  public:
    Vehicle(const VehicleParams& params, const Eigen::Vector3d& position, double yaw,
            Timestamp start);

    // Disarmed, the motors are off: no thrust and the controller's memory is cleared.
    void set_armed(bool armed);
    void set_setpoint(const TrackingSetpoint& setpoint) { setpoint_ = setpoint; }

    // Runs whole fixed steps while time() + step <= now; the remainder waits for the next call,
    // so the physics does not depend on how callers slice time.
    void advance_to(Timestamp now);
    void step_once();

    Timestamp time() const { return time_; }
    bool armed() const { return armed_; }
    // Resting on the ground, not producing enough thrust to lift.
    bool landed() const { return landed_; }
    const Eigen::Vector3d& position() const { return position_; }
    const Eigen::Vector3d& velocity() const { return velocity_; }
    // Total acceleration (thrust, gravity, drag; the ground's reaction excluded).
    Eigen::Vector3d acceleration() const;
    const Eigen::Vector3d& thrust_acceleration() const { return thrust_; }
    double yaw() const { return yaw_; }
    double yaw_rate() const { return yaw_rate_; }
    // Body FLU -> world ENU: body z along the thrust, heading from the yaw.
    Eigen::Quaterniond orientation() const;
    double tilt() const;  // angle between body z and world z, rad
    // Body rates over the last step (finite difference of the orientation).
    const Eigen::Vector3d& angular_rate() const { return angular_rate_; }
    const TrackingSetpoint& setpoint() const { return setpoint_; }
    const VehicleParams& params() const { return params_; }

    // Moves the vehicle (tests, resets); velocity and thrust keep their values.
    void teleport(const Eigen::Vector3d& position) { position_ = position; }

  private:
    Eigen::Vector3d control(double dt);  // the thrust acceleration command
    Eigen::Vector3d drag(const Eigen::Vector3d& v) const;

    VehicleParams params_;
    Timestamp time_;
    bool armed_ = false;
    bool landed_ = true;
    Eigen::Vector3d position_;
    Eigen::Vector3d velocity_ = Eigen::Vector3d::Zero();
    Eigen::Vector3d thrust_ = Eigen::Vector3d::Zero();
    Eigen::Vector3d integral_ = Eigen::Vector3d::Zero();
    Eigen::Vector3d angular_rate_ = Eigen::Vector3d::Zero();
    double yaw_ = 0.0;
    double yaw_rate_ = 0.0;
    TrackingSetpoint setpoint_;
};

// Wraps an angle to (-pi, pi].
double wrap_angle(double a);

}  // namespace kestrel::sim
