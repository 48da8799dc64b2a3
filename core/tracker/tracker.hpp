// The tracking manager: decides every planning cycle what the vehicle flies, and never flies
// anything that was not validated. Inputs (vehicle state, detections, depth frames, commands)
// arrive through the on_* calls; plan_cycle() runs the state machine and the planning pipeline
// at the plan rate; publish() fills the snapshot the control lane's setpoint stream samples
// (setpoint_stream.hpp); pop_request() hands out the autopilot commands the tracker wants sent
// (arm, offboard, land). Everything here runs in the planning lane.
//
// States and their transitions are in tracker_cycle_impl.hpp; the memory of every stage lives
// in this object (sized by Caps), nothing is allocated after construction.
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <limits>

#include "base/reject_counter.hpp"
#include "base/ring_buffer.hpp"
#include "hal/autopilot_link.hpp"
#include "hal/clock.hpp"
#include "hal/target_cameras.hpp"
#include "map/rolling_map.hpp"
#include "predict/bezier_regression.hpp"
#include "predict/target_predictor.hpp"
#include "tracker/braking.hpp"
#include "tracker/committed_trajectory.hpp"
#include "tracker/plan_checks.hpp"
#include "tracker/planning_pipeline.hpp"
#include "tracker/pose_history.hpp"
#include "tracker/setpoint_stream.hpp"
#include "tracker/target_goals.hpp"
#include "tracker/tracker_config.hpp"
#include "tracker/tracker_types.hpp"
#include "traj/boundary_quintic.hpp"

namespace kestrel::tracker {

struct TrackerCounters {
    std::uint64_t cycles = 0;
    std::uint64_t plans_committed = 0;
    std::uint64_t plans_failed = 0;
    std::uint64_t brakes = 0;
    std::uint64_t escapes = 0;            // moves out of an obstacle's inflated margin
    std::uint64_t guided_plans = 0;       // committed plans along a grid path (stuck)
    std::uint64_t earlier_stops = 0;      // plans flown up to an earlier safe stop than their end
    std::uint64_t safety_violations = 0;  // cycles whose committed trajectory collided
    std::uint64_t unverified_brakes = 0;  // brakes flown although not verified free
    std::uint64_t path_brakes = 0;        // of brakes: along the committed trajectory
    std::uint64_t detections_used = 0;
    std::uint64_t depth_frames = 0;
    std::uint64_t depth_frames_deferred = 0;  // taking off with no target to mask yet
    std::uint64_t estimator_resets = 0;
    std::uint64_t plans_failed_injected = 0;  // of plans_failed: forced by fault injection
    std::uint64_t transitions = 0;
};

template <typename Caps>
class Tracker {
  public:
    using Map = map::RollingMap<Caps::kMapCellsXY, Caps::kMapCellsZ, Caps::kMapRays>;
    using Trajectory = traj::PiecewiseTrajectory<Caps::kTrajectoryPieces>;
    using Committed = CommittedTrajectory<Caps::kTrajectoryPieces>;

    using Snapshot = SetpointSnapshot<Caps::kTrajectoryPieces>;
    // brake_from commits a path brake's pieces as one trajectory; one that did not fit would
    // leave the vehicle on the trajectory it meant to brake from.
    static_assert(Caps::kTrajectoryPieces >= static_cast<std::size_t>(kPathBrakePieces),
                  "a path brake must fit one committed trajectory");

    Tracker() : predictor_(method_) {}
    Tracker(const Tracker&) = delete;
    Tracker& operator=(const Tracker&) = delete;

    // kInvalidArgument when the configuration is invalid or does not fit the capacities.
    Status configure(const TrackerConfig& config) {
        if (config.validate() != Status::kOk) return Status::kInvalidArgument;
        if (config.map.validate(Caps::kMapCellsZ, Caps::kMapRays) != Status::kOk)
            return Status::kInvalidArgument;
        config_ = config;
        if (predictor_.configure(config_.predictor) != Status::kOk) return Status::kInvalidArgument;
        if (pipeline_.configure(config_) != Status::kOk) return Status::kInvalidArgument;
        configured_ = true;
        return Status::kOk;
    }
    // A clock read only to time the stages for reports (the wall clock in simulation).
    void set_stopwatch(const hal::Clock* stopwatch) {
        stopwatch_ = stopwatch;
        pipeline_.set_stopwatch(stopwatch);
    }

    // --- commands (ground station, command line, mission script) ----------------------------
    void command_takeoff() { pending_command_ = Command::kTakeoff; }
    void command_start_tracking() { pending_command_ = Command::kStartTracking; }
    void command_stop_tracking() { pending_command_ = Command::kStopTracking; }
    void command_land() { pending_command_ = Command::kLand; }
    // The same by value; false for a value that names no command.
    bool command(TrackerCommand command) {
        switch (command) {
            case TrackerCommand::kTakeoff:
                command_takeoff();
                return true;
            case TrackerCommand::kStartTracking:
                command_start_tracking();
                return true;
            case TrackerCommand::kStopTracking:
                command_stop_tracking();
                return true;
            case TrackerCommand::kLand:
                command_land();
                return true;
        }
        return false;
    }

    // --- inputs -------------------------------------------------------------------------------
    void on_vehicle_state(const hal::VehicleState& state);
    void on_link_health(const hal::LinkHealth& health, Timestamp now) {
        if (health.connected) {
            link_lost_ = false;
        } else if (!link_lost_) {
            link_lost_ = true;
            link_lost_since_ = now;
        }
    }
    // True when the detection became a target observation.
    bool on_detection(const hal::TargetDetection& detection,
                      const Eigen::Isometry3d& camera_to_body);
    // Fills the frame's body pose and target mask, then integrates it.
    map::IntegrationReport on_depth_frame(map::DepthFrame& frame);

    // Benchmark protocol of the paper: the planner is given the target's true future instead of
    // predicting it from detections. Each call also counts as seeing the target at `now`.
    void set_external_prediction(const predict::TargetPrediction& prediction, Timestamp now) {
        external_prediction_ = prediction;
        use_external_prediction_ = true;
        last_detection_ = now;
        have_detection_ = true;
        last_seen_ = prediction.position(now);
    }
    // What the planners use: the predictor's answer, or the external one.
    const predict::TargetPrediction& current_prediction() const {
        return use_external_prediction_ ? external_prediction_ : predictor_.prediction();
    }

    // --- fault injection (simulation tests) --------------------------------------------------
    // Until `until`, every tracking and re-locating plan fails as if the search had found no
    // path (outcome kSearchFailed, counted in plans_failed and plans_failed_injected), so the
    // tests can check what the tracker does without a plan.
    void inject_planner_failure(Timestamp until) { planner_failure_until_ = until; }

    // --- cycles -------------------------------------------------------------------------------
    const CycleStatus& plan_cycle(Timestamp now);
    // What the setpoint stream needs, as of now (after each planning-lane task).
    void publish(Snapshot& out) const {
        out.published = true;
        out.commanding = commanding();
        out.hover_point = hover_point_;
        out.committed = committed_;
        out.yaw.state = state_;
        out.yaw.prediction = current_prediction();
        out.yaw.have_detection = have_detection_;
        out.yaw.last_detection = last_detection_;
        out.yaw.last_seen = last_seen_;
        out.estimator_resets = counters_.estimator_resets;
    }
    bool pop_request(hal::AutopilotCommand& command, double& value) {
        if (requests_.empty()) return false;
        command = requests_.front().command;
        value = requests_.front().value;
        requests_.pop_front();
        return true;
    }

    // --- introspection --------------------------------------------------------------------------
    TrackerState state() const { return state_; }
    Timestamp state_entered() const { return state_entered_; }
    const CycleStatus& status() const { return status_; }
    const TrackerCounters& counters() const { return counters_; }
    const RejectCounter<TrackerReject>& rejects() const { return rejects_; }
    const predict::TargetPredictorBase& predictor() const { return predictor_; }
    const Map& occupancy() const { return map_; }
    Map& occupancy() { return map_; }
    const Committed& committed() const { return committed_; }
    const hal::VehicleState& vehicle() const { return vehicle_; }
    Timestamp last_detection() const { return last_detection_; }
    const PlanningPipeline<Caps>& pipeline() const { return pipeline_; }
    const TrackerConfig& config() const { return config_; }

  private:
    enum class Command : std::uint8_t { kNone, kTakeoff, kStartTracking, kStopTracking, kLand };
    struct Request {
        hal::AutopilotCommand command;
        double value;
    };

    // tracker_cycle_impl.hpp
    void handle_command(Timestamp now);
    bool handle_vehicle_conditions(Timestamp now);
    void run_state(Timestamp now, bool safety_ok, const CollisionCheck& check);
    void step_takeoff(Timestamp now);
    void step_tracking(Timestamp now);
    void step_relocating(Timestamp now, bool safety_ok);
    void step_emergency(Timestamp now);
    PlanOutcome plan_towards_target(Timestamp now);
    PlanOutcome plan_relocation(Timestamp now);
    bool guidance_wanted(Timestamp now, const Eigen::Vector3d& target);
    void stop_guiding();
    PlanOutcome injected_plan_failure();
    bool brake_from(Timestamp start);
    // earlier_stops: a tracking plan (replanned every cycle) may be flown to an earlier safe
    // stop; a re-location plan (planned once, so it must reach its goal) may not.
    PlanOutcome commit_plan(PlanOutcome outcome, Timestamp start_time,
                            const map::OccupancyQuery& fenced, bool earlier_stops);
    PlanOutcome escape(Timestamp start_time, const traj::KinematicState& start,
                       const map::OccupancyQuery& fenced);
    bool retreat_from_target(Timestamp start_time, const traj::KinematicState& start,
                             const predict::TargetPrediction& prediction,
                             const map::OccupancyQuery& fenced);
    bool commit_short_move(Timestamp start_time, const traj::KinematicState& start,
                           const traj::KinematicState& to, const map::OccupancyQuery* map,
                           double speed);
    bool stop_is_safe(Trajectory& trajectory, const map::OccupancyQuery& map, bool earlier_stops);
    void keep_flying_or_brake(Timestamp now);
    void enter(TrackerState next, TransitionReason reason, Timestamp now);
    void request(hal::AutopilotCommand command, Timestamp now, double value = 0.0);
    traj::KinematicState plan_start(Timestamp start) const;
    bool target_ready(Timestamp now) const;
    bool commanding() const;
    bool airborne_state() const;

    const Eigen::AlignedBox3d& fence() const { return config_.fence; }
    Timestamp stopwatch_now() const {
        return stopwatch_ != nullptr ? stopwatch_->now() : Timestamp();
    }

    TrackerConfig config_;
    bool configured_ = false;
    const hal::Clock* stopwatch_ = nullptr;

    predict::BezierRegression method_;
    predict::TargetPredictor<Caps::kObservations> predictor_;
    Map map_;
    PoseHistory<Caps::kPoseHistory> poses_;
    PlanningPipeline<Caps> pipeline_;
    Committed committed_;
    Trajectory candidate_;

    TrackerState state_ = TrackerState::kIdle;
    Timestamp state_entered_;
    TransitionReason last_reason_ = TransitionReason::kNone;
    Command pending_command_ = Command::kNone;
    bool tracking_wanted_ = false;
    bool relocate_planned_ = false;
    bool expect_offboard_ = false;
    bool override_seen_ = false;
    bool reset_seen_ = false;
    bool link_lost_ = false;
    Timestamp link_lost_since_;
    Timestamp planner_failure_until_;                // inject_planner_failure()
    static constexpr std::size_t kRequestKinds = 6;  // hal::AutopilotCommand values
    Timestamp last_request_[kRequestKinds] = {};
    bool requested_[kRequestKinds] = {};

    hal::VehicleState vehicle_;
    bool have_vehicle_ = false;
    Eigen::Vector3d hover_point_ = Eigen::Vector3d::Zero();
    Eigen::Vector3d takeoff_goal_ = Eigen::Vector3d::Zero();
    bool climb_committed_ = false;
    bool braking_ = false;  // the last thing committed is a brake
    Timestamp last_detection_;
    bool have_detection_ = false;
    Eigen::Vector3d last_seen_ = Eigen::Vector3d::Zero();
    Eigen::Vector3d stuck_anchor_ = Eigen::Vector3d::Zero();  // guidance_wanted()
    bool stuck_anchor_valid_ = false;
    Timestamp stuck_since_;
    bool guiding_ = false;

    predict::TargetPrediction external_prediction_;
    bool use_external_prediction_ = false;
    std::int64_t predict_us_since_cycle_ = 0;
    RingBuffer<Request, 8> requests_;
    CycleStatus status_;
    TrackerCounters counters_;
    RejectCounter<TrackerReject> rejects_;
};

}  // namespace kestrel::tracker

#include "tracker/tracker_cycle_impl.hpp"
#include "tracker/tracker_inputs_impl.hpp"
#include "tracker/tracker_plan_impl.hpp"
