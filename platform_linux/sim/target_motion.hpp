// Human-like random target motion for benchmarks and the simulator: a walker/runner on the
// ground plane that cruises, turns, stops and sprints at random, with bounded speed and
// acceleration and continuous velocity. Seeded: the same seed gives the same path everywhere.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "base/rng.hpp"

namespace kestrel::sim {

struct TargetMotionConfig {
    double mean_speed = 1.5;         // m/s, the long-run average the cruise speed is chosen around
    double max_speed = 2.9;          // m/s, never exceeded (sprints go up to it)
    double max_accel = 3.0;          // m/s^2, bound on |dv/dt|
    double height = 1.0;             // m, constant z of the target's centre
    double turn_rate_hz = 0.35;      // mean rate of heading changes
    double max_turn_rad = 2.0;       // largest single heading change
    double stop_rate_hz = 0.04;      // mean rate of stops
    double sprint_rate_hz = 0.05;    // mean rate of sprints
    double arena_half_size = 1.0e9;  // m; the target turns back inside +-this (x and y)
    double step_s = 0.01;            // integration step; samples are taken on this grid
};

// The paper's Table II target scenarios (mean / max speed), shared by benchmarks, tests and the
// simulator.
struct TargetScenario {
    const char* name;
    double mean_speed;
    double max_speed;
};
inline constexpr TargetScenario kTargetScenarios[] = {
    {"simple", 1.2, 2.3}, {"medium", 1.5, 2.9}, {"hard", 2.1, 3.9}};

struct TargetSample {
    double t = 0.0;
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
    Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
};

class TargetMotion {
  public:
    TargetMotion(const TargetMotionConfig& config, std::uint64_t seed,
                 const Eigen::Vector3d& start = Eigen::Vector3d::Zero());

    // Advances one integration step and returns the new state.
    const TargetSample& step();
    const TargetSample& state() const { return state_; }

    // Convenience: `duration_s` of motion sampled every step (the start included).
    static std::vector<TargetSample> generate(const TargetMotionConfig& config, std::uint64_t seed,
                                              double duration_s);

  private:
    enum class Mode { kCruise, kStop, kSprint };
    void maybe_change_plan();
    double mode_speed() const;

    TargetMotionConfig config_;
    Rng rng_;
    TargetSample state_;
    Mode mode_ = Mode::kCruise;
    double mode_until_ = 0.0;
    double heading_ = 0.0;
    double cruise_speed_ = 0.0;
};

}  // namespace kestrel::sim
