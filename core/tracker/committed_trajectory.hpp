// The trajectory being flown, with stitching: a new plan starts a fixed look-ahead after the
// planning time, from the committed trajectory's own state there, so position, velocity and
// acceleration are continuous at the switch. Until the switch the old trajectory keeps flying,
// so two are kept: the active one and the next one with its start time.
//
// Before the first trajectory's start nothing is defined (callers check `covers`); after the
// last trajectory's end the state is its end position at rest (the tracker brakes before a
// moving end is reached; this is the last line of defence, not the plan).
#pragma once

#include <cstddef>

#include "base/time.hpp"
#include "traj/kinematic_state.hpp"
#include "traj/piecewise_trajectory.hpp"

namespace kestrel::tracker {

template <std::size_t MaxPieces>
class CommittedTrajectory {
  public:
    using Trajectory = traj::PiecewiseTrajectory<MaxPieces>;

    bool empty() const { return !slots_[active_].valid; }
    void clear() {
        slots_[0].valid = false;
        slots_[1].valid = false;
    }

    // `trajectory` is flown from `start` on. A next trajectory that has not started by then is
    // replaced. Returns false (nothing changed) for an empty trajectory.
    bool commit(const Trajectory& trajectory, Timestamp start) {
        if (trajectory.empty()) return false;
        Slot& next = slots_[1 - active_];
        if (!slots_[active_].valid || start <= slots_[active_].start) {
            // Nothing of the active trajectory remains in use: replace it directly.
            slots_[active_].trajectory = trajectory;
            slots_[active_].start = start;
            slots_[active_].valid = true;
            next.valid = false;
            return true;
        }
        next.trajectory = trajectory;
        next.start = start;
        next.valid = true;
        return true;
    }

    // Makes the next trajectory active once its start time has come.
    void advance(Timestamp now) {
        Slot& next = slots_[1 - active_];
        if (next.valid && now >= next.start) {
            slots_[active_].valid = false;
            active_ = 1 - active_;
        }
    }

    bool covers(Timestamp t) const { return !empty() && t >= slots_[active_].start; }

    // The state flown at time t (see the file comment for times past the end).
    traj::KinematicState state_at(Timestamp t) const {
        const Slot& s = slot_at(t);
        const double local = (t - s.start).seconds();
        if (local >= s.trajectory.duration()) return rest_at_end(s);
        return s.trajectory.state(local < 0.0 ? 0.0 : local);
    }

    // The end of the last trajectory, and the state there (as planned, velocity included).
    Timestamp end_time() const {
        const Slot& s = last();
        return s.start + Duration::from_seconds(s.trajectory.duration());
    }
    traj::KinematicState planned_end_state() const {
        const Slot& s = last();
        return s.trajectory.state(s.trajectory.duration());
    }

    // The trajectory flying at t (covers(t) must hold) and t's time within it.
    traj::TrajectoryView path_at(Timestamp t, double& local) const {
        const Slot& s = slot_at(t);
        local = (t - s.start).seconds();
        return s.trajectory.view();
    }

    // Calls visit(Timestamp, const KinematicState&) every `step` seconds from `from` to the
    // end (and once there), at most `max_samples` times; stops when visit returns false.
    // Returns the number of calls.
    template <typename Visitor>
    int sample(Timestamp from, double step, int max_samples, Visitor&& visit) const {
        if (empty() || !(step > 0.0)) return 0;
        const Timestamp end = end_time();
        int calls = 0;
        for (int k = 0; calls < max_samples; ++k) {
            Timestamp t = from + Duration::from_seconds(step * k);
            const bool last_sample = t >= end;
            if (last_sample) t = end;
            ++calls;
            if (!visit(t, state_at(t))) break;
            if (last_sample) break;
        }
        return calls;
    }

    // Moves everything by `delta` (an estimator reset re-anchors the plan in the new frame).
    void shift(const Eigen::Vector3d& delta) {
        for (Slot& s : slots_) {
            if (!s.valid) continue;
            Trajectory moved;
            for (std::size_t i = 0; i < s.trajectory.piece_count(); ++i) {
                traj::PieceCoefficients c = s.trajectory.piece(i).coeffs;
                c.row(0) += delta.transpose();
                if (!moved.push_back(c, s.trajectory.piece(i).duration)) return;
            }
            s.trajectory = moved;
        }
    }

  private:
    struct Slot {
        Trajectory trajectory;
        Timestamp start;
        bool valid = false;
    };
    const Slot& slot_at(Timestamp t) const {
        const Slot& next = slots_[1 - active_];
        return next.valid && t >= next.start ? next : slots_[active_];
    }
    const Slot& last() const {
        const Slot& next = slots_[1 - active_];
        return next.valid ? next : slots_[active_];
    }
    static traj::KinematicState rest_at_end(const Slot& s) {
        traj::KinematicState end;
        end.p = s.trajectory.position(s.trajectory.duration());
        return end;
    }

    Slot slots_[2];
    int active_ = 0;
};

}  // namespace kestrel::tracker
