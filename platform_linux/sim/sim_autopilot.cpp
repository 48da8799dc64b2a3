#include "platform_linux/sim/sim_autopilot.hpp"

#include <algorithm>
#include <cmath>

namespace kestrel::sim {

namespace {
// Near enough to the ground for this long while landing: the land detector fires.
constexpr double kGroundContactHeight = 0.05;
constexpr Duration kLandDetectTime = Duration::from_ms(300);
// Armed on the ground the motors idle: a downward velocity request keeps thrust below weight.
constexpr double kIdleDownSpeed = 0.5;

bool finite(const Eigen::Vector3d& v) { return v.allFinite(); }
}  // namespace

SimAutopilot::SimAutopilot(const SimAutopilotConfig& config, const Eigen::Vector3d& start,
                           double yaw, Timestamp start_time)
    : config_(config),
      vehicle_(config.vehicle, start, yaw, start_time),
      now_(start_time),
      link_lost_until_(start_time),
      next_state_(start_time),
      next_heartbeat_(start_time) {
    hold_here();
}

hal::FlightMode SimAutopilot::mode() const {
    switch (phase_) {
        case Phase::kOffboard:
            return hal::FlightMode::kOffboard;
        case Phase::kLand:
            return hal::FlightMode::kLand;
        case Phase::kManual:
            return hal::FlightMode::kManual;
        case Phase::kIdle:
            return landed_by_land_ ? hal::FlightMode::kLand : hal::FlightMode::kHold;
        case Phase::kTakeoff:
        case Phase::kHold:
            break;
    }
    return hal::FlightMode::kHold;
}

bool SimAutopilot::streaming() const {
    return has_setpoint_ && now_ - last_setpoint_time_ <= config_.offboard_max_gap &&
           now_ - stream_start_ >= config_.offboard_min_stream;
}

void SimAutopilot::hold_here() {
    hold_ = TrackingSetpoint{};
    hold_.position = vehicle_.position();
    hold_.yaw = vehicle_.yaw();
}

void SimAutopilot::apply_setpoint() {
    TrackingSetpoint sp;
    sp.position = last_setpoint_.position - offset_;  // setpoints come in the reported frame
    sp.velocity = last_setpoint_.velocity;
    sp.acceleration = last_setpoint_.acceleration;
    sp.yaw = last_setpoint_.yaw;
    sp.yaw_rate = last_setpoint_.yaw_rate;
    vehicle_.set_setpoint(sp);
}

// One vehicle step of flight-mode logic, at the vehicle's time.
void SimAutopilot::update_logic() {
    const double dt = config_.vehicle.step.seconds();
    switch (phase_) {
        case Phase::kIdle: {
            TrackingSetpoint idle = hold_;
            idle.z_velocity_only = true;
            idle.velocity = Eigen::Vector3d(0.0, 0.0, -kIdleDownSpeed);
            vehicle_.set_setpoint(idle);
            return;
        }
        case Phase::kTakeoff: {
            const double remaining = takeoff_height_ - hold_.position.z();
            const double climb = std::min(remaining, config_.takeoff_speed * dt);
            hold_.position.z() += climb;
            hold_.velocity.z() = remaining > 1e-9 ? config_.takeoff_speed : 0.0;
            if (remaining <= 1e-9 && std::fabs(vehicle_.position().z() - takeoff_height_) <=
                                         config_.takeoff_done_tolerance) {
                hold_.velocity.setZero();
                phase_ = Phase::kHold;
            }
            vehicle_.set_setpoint(hold_);
            return;
        }
        case Phase::kOffboard:
            if (now_ - last_setpoint_time_ > config_.offboard_max_gap) {
                hold_here();  // PX4's offboard-loss failsafe: hold where it is
                phase_ = Phase::kHold;
                vehicle_.set_setpoint(hold_);
            } else {
                apply_setpoint();
            }
            return;
        case Phase::kLand: {
            TrackingSetpoint land = hold_;
            land.z_velocity_only = true;
            land.velocity = Eigen::Vector3d(0.0, 0.0, -config_.land_speed);
            vehicle_.set_setpoint(land);
            return;
        }
        case Phase::kHold:
        case Phase::kManual:
            vehicle_.set_setpoint(hold_);
            return;
    }
}

void SimAutopilot::step(Timestamp now) {
    if (now < now_) return;  // lockstep time never goes back; ignore a stale call
    const Duration physics_step = config_.vehicle.step;
    while (vehicle_.time() + physics_step <= now) {
        now_ = vehicle_.time();
        update_logic();
        vehicle_.step_once();
        now_ = vehicle_.time();
        if (phase_ == Phase::kLand) {
            const bool contact =
                vehicle_.position().z() <= config_.vehicle.ground_z + kGroundContactHeight;
            if (!contact) {
                land_contact_since_ = now_;
            } else if (now_ - land_contact_since_ >= kLandDetectTime) {
                vehicle_.set_armed(false);  // auto-disarm after landing
                phase_ = Phase::kIdle;
                landed_by_land_ = true;
                hold_here();
            }
        }
        emit_frames();
    }
    now_ = now;
}

void SimAutopilot::emit_frames() {
    const Timestamp t = vehicle_.time();
    while (next_heartbeat_ <= t) {
        if (link_up()) {
            health_.last_heartbeat = next_heartbeat_;
            ++health_.frames_received;
        } else {
            ++health_.frames_dropped;
        }
        next_heartbeat_ = next_heartbeat_ + config_.heartbeat_period;
    }
    if (next_state_ <= t) {
        if (link_up()) {
            pending_ = snapshot();
            has_pending_ = true;
            health_.last_state = t;
            ++health_.frames_received;
        } else {
            ++health_.frames_dropped;
        }
        while (next_state_ <= t) next_state_ = next_state_ + config_.state_period;
    }
}

hal::VehicleState SimAutopilot::snapshot() const {
    hal::VehicleState s;
    s.stamp = vehicle_.time();
    s.position = vehicle_.position() + offset_;
    s.velocity = vehicle_.velocity();
    s.orientation = vehicle_.orientation();
    s.angular_rate = vehicle_.angular_rate();
    s.reset_counter = reset_counter_;
    s.armed = vehicle_.armed();
    s.mode = mode();
    return s;
}

bool SimAutopilot::poll_state(hal::VehicleState& out) {
    if (!has_pending_) return false;
    out = pending_;
    has_pending_ = false;
    return true;
}

Status SimAutopilot::send_setpoint(const hal::Setpoint& setpoint) {
    if (!finite(setpoint.position) || !finite(setpoint.velocity) ||
        !finite(setpoint.acceleration) || !std::isfinite(setpoint.yaw) ||
        !std::isfinite(setpoint.yaw_rate)) {
        return Status::kNotFinite;
    }
    if (!link_up()) return Status::kOk;  // sent, never arrives
    if (!has_setpoint_ || now_ - last_setpoint_time_ > config_.offboard_max_gap) {
        stream_start_ = now_;  // a new stream begins
    }
    last_setpoint_ = setpoint;
    last_setpoint_time_ = now_;
    has_setpoint_ = true;
    ++setpoints_received_;
    return Status::kOk;
}

Status SimAutopilot::command(hal::AutopilotCommand command, double value) {
    using hal::AutopilotCommand;
    if (!link_up()) return Status::kNotReady;
    const bool armed = vehicle_.armed();
    const bool landed = vehicle_.landed();
    switch (command) {
        case AutopilotCommand::kArm:
            if (armed) return Status::kOk;
            if (!landed) return Status::kInfeasible;
            vehicle_.set_armed(true);
            phase_ = Phase::kIdle;
            landed_by_land_ = false;
            hold_here();
            return Status::kOk;
        case AutopilotCommand::kDisarm:
            if (!armed) return Status::kOk;
            if (!landed) return Status::kInfeasible;  // no disarm in the air
            vehicle_.set_armed(false);
            phase_ = Phase::kIdle;
            hold_here();
            return Status::kOk;
        case AutopilotCommand::kTakeoff:
            if (!std::isfinite(value) || value <= 0.0) return Status::kInvalidArgument;
            if (!armed || !landed) return Status::kInfeasible;
            hold_here();
            takeoff_height_ = vehicle_.position().z() + value;
            phase_ = Phase::kTakeoff;
            return Status::kOk;
        case AutopilotCommand::kEnterOffboard:
            if (!armed || !streaming()) return Status::kInfeasible;
            phase_ = Phase::kOffboard;
            return Status::kOk;
        case AutopilotCommand::kHold:
            if (!armed) return Status::kInfeasible;
            if (phase_ == Phase::kIdle) return Status::kOk;  // on the ground: stays idle
            hold_here();
            phase_ = Phase::kHold;
            return Status::kOk;
        case AutopilotCommand::kLand:
            if (!armed) return Status::kInfeasible;
            if (phase_ != Phase::kLand) {
                hold_here();
                land_contact_since_ = now_;
                phase_ = Phase::kLand;
            }
            return Status::kOk;
    }
    return Status::kInvalidArgument;
}

hal::LinkHealth SimAutopilot::health() const {
    hal::LinkHealth h = health_;
    h.connected = h.frames_received > 0 && now_ - h.last_heartbeat <= config_.heartbeat_timeout &&
                  now_ - h.last_state <= config_.state_timeout;
    return h;
}

void SimAutopilot::simulate_estimator_reset(const Eigen::Vector3d& offset) {
    offset_ += offset;
    ++reset_counter_;
}

void SimAutopilot::simulate_pilot_override() {
    hold_here();
    phase_ = Phase::kManual;
}

void SimAutopilot::simulate_link_loss(Duration duration) {
    link_lost_until_ = std::max(link_lost_until_, now_ + duration);
}

}  // namespace kestrel::sim
