// The setpoint stream of the control lane. The planning lane (Tracker) publishes a snapshot of
// what the stream needs after each of its tasks: the committed trajectory, whether Kestrel
// commands, and what the yaw follows. The control lane samples the newest snapshot at the
// setpoint rate and turns the heading within the yaw limits, so a long planning cycle never
// holds up a setpoint: the vehicle flies the last committed trajectory meanwhile.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "base/time.hpp"
#include "hal/autopilot_link.hpp"
#include "predict/prediction.hpp"
#include "tracker/committed_trajectory.hpp"
#include "tracker/tracker_config.hpp"
#include "tracker/tracker_types.hpp"
#include "tracker/yaw_planner.hpp"

namespace kestrel::tracker {

// The target counts as seen: a detection no older than `relocate_timeout_s` and a prediction.
// The one test of both lanes (the tracker's states, the setpoint stream's yaw).
inline bool target_seen(bool have_detection, const predict::TargetPrediction& prediction,
                        Timestamp last_detection, Timestamp now, double relocate_timeout_s) {
    return have_detection && prediction.has_value() &&
           (now - last_detection).seconds() <= relocate_timeout_s;
}

// How far an estimator reset moved the frame: the new position against where the last state
// before it said the vehicle would be. Both lanes re-anchor by it.
inline Eigen::Vector3d estimator_jump(const hal::VehicleState& before,
                                      const hal::VehicleState& after) {
    const double dt = (after.stamp - before.stamp).seconds();
    const Eigen::Vector3d expected = before.position + before.velocity * dt;
    return after.position - expected;
}

// What the heading follows (see wanted_yaw()).
struct YawInputs {
    TrackerState state = TrackerState::kIdle;
    predict::TargetPrediction prediction;  // the planners' prediction (or the external one)
    bool have_detection = false;
    Timestamp last_detection;
    Eigen::Vector3d last_seen = Eigen::Vector3d::Zero();

    bool target_ready(Timestamp now, double relocate_timeout_s) const {
        return target_seen(have_detection, prediction, last_detection, now, relocate_timeout_s);
    }
};

// Along the trajectory while moving (the depth camera sees where the vehicle goes), but never
// with the target farther off the heading than the camera array covers; when slow, towards
// where the target is (or, when lost, where the prediction put it); with the target lost in
// HOLD, or re-locating with nowhere left to look, turning on the spot so the camera array sweeps
// all around. Or always towards the target (kFaceTarget). `s` is the setpoint's state,
// `trajectory_end` the committed trajectory's end.
double wanted_yaw(const TrackerConfig& config, const YawInputs& in, Timestamp now,
                  const traj::KinematicState& s, Timestamp trajectory_end, double current);

template <std::size_t Pieces>
struct SetpointSnapshot {
    bool published = false;   // false until the planning lane's first publication
    bool commanding = false;  // Kestrel flies the vehicle (Tracker::commanding())
    Eigen::Vector3d hover_point = Eigen::Vector3d::Zero();  // flown while nothing is committed
    CommittedTrajectory<Pieces> committed;
    YawInputs yaw;
    std::uint64_t estimator_resets = 0;  // resets already re-anchored in what is above
};

template <std::size_t Pieces>
class SetpointGenerator {
  public:
    SetpointGenerator() : yaw_(2.0, 6.0) {}

    void configure(const TrackerConfig& config) {
        config_ = config;
        yaw_ = YawPlanner(config.yaw_rate_max, config.yaw_accel_max);
    }

    // Every vehicle state the control lane reads: the first one sets the initial heading. An
    // estimator reset (a new reset counter) moves the frame by the jump; until a snapshot that
    // has re-anchored it arrives, the stream shifts what it samples by that jump itself, so no
    // setpoint is ever sent in the old frame.
    void on_vehicle_state(const hal::VehicleState& state) {
        if (!state.position.allFinite() || !state.velocity.allFinite() ||
            !state.orientation.coeffs().allFinite())
            return;
        if (!have_vehicle_) {
            const Eigen::Vector3d forward =
                state.orientation.normalized() * Eigen::Vector3d::UnitX();
            yaw_.reset(heading_of(forward.x(), forward.y(), 0.0, 1.0e-6));
            have_vehicle_ = true;
        } else if (state.reset_counter != last_state_.reset_counter) {
            reset_shift_[resets_ % kResetShifts] = estimator_jump(last_state_, state);
            ++resets_;
        } else if (state.stamp <= last_state_.stamp) {
            return;  // the tracker's pose history refuses it too
        }
        last_state_ = state;
    }
    // False when Kestrel must not command (idle, landing, a pilot in control, nothing
    // published yet).
    bool make(Timestamp now, const SetpointSnapshot<Pieces>& snapshot, hal::Setpoint& out) {
        if (!snapshot.published || !snapshot.commanding || !have_vehicle_) return false;
        traj::KinematicState s;
        if (!snapshot.committed.empty()) {
            s = snapshot.committed.state_at(now);  // before the first start: its start state
        } else {
            s.p = snapshot.hover_point;
        }
        s.p += pending_shift(snapshot.estimator_resets);
        const double dt =
            have_setpoint_time_ ? std::max((now - last_setpoint_).seconds(), 1.0e-3) : 0.02;
        last_setpoint_ = now;
        have_setpoint_time_ = true;
        const double wanted =
            wanted_yaw(config_, snapshot.yaw, now, s, snapshot.committed.end_time(), yaw_.yaw());
        out.yaw = yaw_.step(wanted, dt);
        out.stamp = now;
        out.position = s.p;
        out.velocity = s.v;
        out.acceleration = s.a;
        out.yaw_rate = yaw_.rate();
        ++setpoints_;
        return true;
    }

    std::uint64_t setpoints() const { return setpoints_; }
    double yaw() const { return yaw_.yaw(); }

  private:
    static constexpr std::uint64_t kResetShifts = 4;  // resets the snapshot may lag behind

    // The jumps of the resets seen here but not yet in the snapshot.
    Eigen::Vector3d pending_shift(std::uint64_t applied) const {
        Eigen::Vector3d shift = Eigen::Vector3d::Zero();
        const std::uint64_t first =
            resets_ > applied + kResetShifts ? resets_ - kResetShifts : applied;
        for (std::uint64_t i = first; i < resets_; ++i) shift += reset_shift_[i % kResetShifts];
        return shift;
    }

    TrackerConfig config_;
    YawPlanner yaw_;
    bool have_vehicle_ = false;
    hal::VehicleState last_state_;
    std::uint64_t resets_ = 0;
    Eigen::Vector3d reset_shift_[kResetShifts] = {};
    Timestamp last_setpoint_;
    bool have_setpoint_time_ = false;
    std::uint64_t setpoints_ = 0;
};

}  // namespace kestrel::tracker
