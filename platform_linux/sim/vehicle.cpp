#include "platform_linux/sim/vehicle.hpp"

#include <algorithm>
#include <cmath>

#include "math/constants.hpp"

namespace kestrel::sim {

namespace {
using kestrel::math::kPi;

// Scales the horizontal part of v down to at most `limit`; true when it had to.
bool limit_horizontal(Eigen::Vector3d& v, double limit) {
    const double n = std::hypot(v.x(), v.y());
    if (n <= limit) return false;
    const double s = n > 0.0 ? limit / n : 0.0;
    v.x() *= s;
    v.y() *= s;
    return true;
}
}  // namespace

double wrap_angle(double a) {
    a = std::fmod(a + kPi, 2.0 * kPi);
    if (a <= 0.0) a += 2.0 * kPi;
    return a - kPi;
}

Vehicle::Vehicle(const VehicleParams& params, const Eigen::Vector3d& position, double yaw,
                 Timestamp start)
    : params_(params), time_(start), position_(position), yaw_(wrap_angle(yaw)) {
    landed_ = position_.z() <= params_.ground_z + 1e-9;
    // Started in the air: hovering thrust (it falls if it is not armed).
    if (!landed_) thrust_ = Eigen::Vector3d(0.0, 0.0, params_.gravity);
    setpoint_.position = position;
    setpoint_.yaw = yaw_;
}

void Vehicle::set_armed(bool armed) {
    if (armed == armed_) return;
    armed_ = armed;
    integral_.setZero();
    if (!armed_) thrust_.setZero();
}

Eigen::Vector3d Vehicle::drag(const Eigen::Vector3d& v) const {
    return -(params_.drag_linear + params_.drag_quadratic * v.norm()) * v;
}

Eigen::Vector3d Vehicle::acceleration() const {
    return thrust_ - Eigen::Vector3d(0.0, 0.0, params_.gravity) + drag(velocity_);
}

Eigen::Vector3d Vehicle::control(double dt) {
    const VehicleParams& k = params_;
    const TrackingSetpoint& sp = setpoint_;
    // Position loop with velocity feed-forward.
    Eigen::Vector3d v_sp;
    v_sp.x() = k.position_gain_xy * (sp.position.x() - position_.x()) + sp.velocity.x();
    v_sp.y() = k.position_gain_xy * (sp.position.y() - position_.y()) + sp.velocity.y();
    v_sp.z() = sp.z_velocity_only
                   ? sp.velocity.z()
                   : k.position_gain_z * (sp.position.z() - position_.z()) + sp.velocity.z();
    limit_horizontal(v_sp, k.v_max_xy);
    v_sp.z() = std::clamp(v_sp.z(), -k.v_max_down, k.v_max_up);

    // Velocity loop with acceleration feed-forward.
    const Eigen::Vector3d error = v_sp - velocity_;
    Eigen::Vector3d a_sp = sp.acceleration - k.drag_feedforward * drag(sp.velocity) + integral_;
    a_sp.x() += k.velocity_gain_xy * error.x();
    a_sp.y() += k.velocity_gain_xy * error.y();
    a_sp.z() += k.velocity_gain_z * error.z();
    bool saturated_xy = limit_horizontal(a_sp, k.a_max_xy);
    bool saturated_z = std::fabs(a_sp.z()) > k.a_max_z;
    a_sp.z() = std::clamp(a_sp.z(), -k.a_max_z, k.a_max_z);

    // Thrust and tilt limits, vertical first (PX4's priority: keep the height).
    Eigen::Vector3d f = a_sp + Eigen::Vector3d(0.0, 0.0, k.gravity);
    const double f_max = k.thrust_to_weight * k.gravity;
    const double f_min = k.min_thrust_fraction * k.gravity;
    if (f.z() < f_min || f.z() > f_max) saturated_z = true;
    f.z() = std::clamp(f.z(), f_min, f_max);
    const double by_tilt = f.z() * std::tan(k.max_tilt_rad);
    const double by_thrust = std::sqrt(std::max(f_max * f_max - f.z() * f.z(), 0.0));
    if (limit_horizontal(f, std::min(by_tilt, by_thrust))) saturated_xy = true;

    // Conditional integration; nothing accumulates while sitting on the ground.
    if (!landed_) {
        if (!saturated_xy) {
            integral_.x() += k.velocity_integral_xy * error.x() * dt;
            integral_.y() += k.velocity_integral_xy * error.y() * dt;
        }
        if (!saturated_z) integral_.z() += k.velocity_integral_z * error.z() * dt;
        integral_ = integral_.cwiseMax(-k.integral_limit).cwiseMin(k.integral_limit);
    }

    // Yaw: proportional with feed-forward, rate limited.
    yaw_rate_ = std::clamp(k.yaw_gain * wrap_angle(sp.yaw - yaw_) + sp.yaw_rate, -k.max_yaw_rate,
                           k.max_yaw_rate);
    return f;
}

void Vehicle::step_once() {
    const double dt = params_.step.seconds();
    const Eigen::Quaterniond before = orientation();
    const Eigen::Vector3d f_cmd = armed_ ? control(dt) : Eigen::Vector3d::Zero();
    if (!armed_) yaw_rate_ = 0.0;
    const double tau = params_.attitude_time_constant_s;
    const Eigen::Vector3d g(0.0, 0.0, params_.gravity);

    // RK4 on (p, v, f) with the command held over the step.
    struct State {
        Eigen::Vector3d p, v, f;
    };
    auto deriv = [&](const State& s) {
        return State{s.v, s.f - g + drag(s.v), (f_cmd - s.f) / tau};
    };
    auto add = [](const State& s, const State& d, double h) {
        return State{s.p + h * d.p, s.v + h * d.v, s.f + h * d.f};
    };
    const State s0{position_, velocity_, thrust_};
    const State k1 = deriv(s0);
    const State k2 = deriv(add(s0, k1, 0.5 * dt));
    const State k3 = deriv(add(s0, k2, 0.5 * dt));
    const State k4 = deriv(add(s0, k3, dt));
    position_ = s0.p + dt / 6.0 * (k1.p + 2.0 * k2.p + 2.0 * k3.p + k4.p);
    velocity_ = s0.v + dt / 6.0 * (k1.v + 2.0 * k2.v + 2.0 * k3.v + k4.v);
    thrust_ = s0.f + dt / 6.0 * (k1.f + 2.0 * k2.f + 2.0 * k3.f + k4.f);

    // The ground holds the vehicle up and, while it cannot lift, stops it sliding.
    landed_ = false;
    if (position_.z() <= params_.ground_z) {
        position_.z() = params_.ground_z;
        if (velocity_.z() < 0.0) velocity_.z() = 0.0;
        if (thrust_.z() <= params_.gravity) {
            velocity_.setZero();
            landed_ = true;
        }
    }
    if (!landed_) yaw_ = wrap_angle(yaw_ + yaw_rate_ * dt);

    time_ = time_ + params_.step;
    const Eigen::AngleAxisd delta(before.conjugate() * orientation());
    angular_rate_ = delta.axis() * (delta.angle() / dt);
}

void Vehicle::advance_to(Timestamp now) {
    while (time_ + params_.step <= now) step_once();
}

Eigen::Quaterniond Vehicle::orientation() const {
    const double n = thrust_.norm();
    const Eigen::Vector3d z_b = n > 1e-6 ? Eigen::Vector3d(thrust_ / n) : Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d x_c(std::cos(yaw_), std::sin(yaw_), 0.0);
    Eigen::Vector3d y_b = z_b.cross(x_c);
    // Tilt is limited below 90 degrees, so z_b is never parallel to the horizontal x_c.
    y_b.normalize();
    const Eigen::Vector3d x_b = y_b.cross(z_b);
    Eigen::Matrix3d r;
    r.col(0) = x_b;
    r.col(1) = y_b;
    r.col(2) = z_b;
    return Eigen::Quaterniond(r).normalized();
}

double Vehicle::tilt() const {
    const double n = thrust_.norm();
    if (n <= 1e-6) return 0.0;
    return std::acos(std::clamp(thrust_.z() / n, -1.0, 1.0));
}

}  // namespace kestrel::sim
