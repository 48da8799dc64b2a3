#include "platform_linux/sim/target_motion.hpp"

#include <algorithm>
#include <cmath>

#include "math/constants.hpp"

namespace kestrel::sim {

namespace {
using kestrel::math::kPi;
// How quickly the walker takes up a new wanted velocity (before the acceleration clip).
constexpr double kResponseTime = 0.25;
}  // namespace

TargetMotion::TargetMotion(const TargetMotionConfig& config, std::uint64_t seed,
                           const Eigen::Vector3d& start)
    : config_(config), rng_(seed) {
    state_.position = start;
    state_.position.z() = config_.height;
    heading_ = rng_.uniform(-kPi, kPi);
    // Stops pull the average down; cruising a little above the mean compensates.
    cruise_speed_ = std::min(config_.max_speed, config_.mean_speed * rng_.uniform(0.85, 1.25));
}

double TargetMotion::mode_speed() const {
    switch (mode_) {
        case Mode::kStop:
            return 0.0;
        case Mode::kSprint:
            return config_.max_speed;
        case Mode::kCruise:
            break;
    }
    return cruise_speed_;
}

void TargetMotion::maybe_change_plan() {
    const double dt = config_.step_s;
    if (mode_ != Mode::kCruise && state_.t >= mode_until_) mode_ = Mode::kCruise;
    if (mode_ == Mode::kCruise) {
        if (rng_.uniform01() < config_.stop_rate_hz * dt) {
            mode_ = Mode::kStop;
            mode_until_ = state_.t + rng_.uniform(0.5, 2.0);
        } else if (rng_.uniform01() < config_.sprint_rate_hz * dt) {
            mode_ = Mode::kSprint;
            mode_until_ = state_.t + rng_.uniform(1.0, 3.0);
        }
    }
    if (rng_.uniform01() < config_.turn_rate_hz * dt) {
        heading_ += rng_.uniform(-config_.max_turn_rad, config_.max_turn_rad);
        cruise_speed_ = std::min(config_.max_speed, config_.mean_speed * rng_.uniform(0.85, 1.25));
    }
    // Near the arena's edge, head back towards the middle.
    const double limit = config_.arena_half_size;
    const Eigen::Vector3d& p = state_.position;
    if (std::fabs(p.x()) > limit || std::fabs(p.y()) > limit) {
        heading_ = std::atan2(-p.y(), -p.x()) + rng_.uniform(-0.5, 0.5);
    }
}

const TargetSample& TargetMotion::step() {
    const double dt = config_.step_s;
    maybe_change_plan();
    const Eigen::Vector3d wanted(std::cos(heading_) * mode_speed(),
                                 std::sin(heading_) * mode_speed(), 0.0);
    // Chase the wanted velocity with a first-order response, clipped to the acceleration bound.
    Eigen::Vector3d accel = (wanted - state_.velocity) / kResponseTime;
    const double a = accel.norm();
    if (a > config_.max_accel) accel *= config_.max_accel / a;
    const Eigen::Vector3d previous = state_.velocity;
    state_.velocity += accel * dt;
    const double speed = state_.velocity.norm();
    if (speed > config_.max_speed) state_.velocity *= config_.max_speed / speed;
    state_.position += 0.5 * (previous + state_.velocity) * dt;  // trapezoid: C1 position
    state_.t += dt;
    return state_;
}

std::vector<TargetSample> TargetMotion::generate(const TargetMotionConfig& config,
                                                 std::uint64_t seed, double duration_s) {
    TargetMotion motion(config, seed);
    const auto steps = static_cast<std::size_t>(std::llround(duration_s / config.step_s));
    std::vector<TargetSample> samples;
    samples.reserve(steps + 1);
    samples.push_back(motion.state());
    for (std::size_t i = 0; i < steps; ++i) samples.push_back(motion.step());
    return samples;
}

}  // namespace kestrel::sim
