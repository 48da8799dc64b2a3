// The flight software as one object: the tracker, the hardware it talks to, and the static task
// table the scheduler runs. The flight binary, the simulator and the HIL all build this same
// object over their own implementations of the hal interfaces.
//
// Tasks (rates and declared budgets from the board, table in flight_task_table()):
//   control lane (every tick, short):
//     link      poll the vehicle state and link health, hand them to the planning lane
//     setpoint  sample the newest published snapshot's committed trajectory and send it
//     health    forward the tracker's autopilot requests
//   planning lane (long; its budget per tick is the shortest gap between plan releases, within
//   which sense + plan must end, flight_lane_budgets()):
//     plan      the tracker's planning cycle
//     sense     depth frames into the map, target detections into the predictor
// The lanes share nothing but three lock-free exchanges: vehicle states and link health to the
// planning lane (each task first takes those stamped at or before its own release, so what it
// sees does not depend on thread timing), the tracker's snapshot to the control lane after every
// planning task, and the autopilot requests. tick() runs both lanes in one thread (simulator,
// HIL, replay: bit-exact); tick_lane() runs one, for a thread per lane on the flight computer.
#pragma once

#include <array>

#include "base/latest_value.hpp"
#include "base/spsc_queue.hpp"
#include "base/static_vector.hpp"
#include "board_config.hpp"
#include "hal/autopilot_link.hpp"
#include "hal/clock.hpp"
#include "hal/depth_camera.hpp"
#include "hal/log.hpp"
#include "hal/target_cameras.hpp"
#include "sched/scheduler.hpp"
#include "tracker/tracker.hpp"

namespace kestrel::tracker {

// Told about every planning cycle (the simulator's report, the flight log).
class CycleObserver {
  public:
    virtual void on_cycle(const CycleStatus& status) = 0;

  protected:
    ~CycleObserver() = default;
};

// Rates and declared budgets of the tasks; the board's by default.
struct TaskRates {
    std::uint32_t link_hz = board::kLinkHz;
    std::uint32_t sense_hz = board::kSenseHz;
    std::uint32_t plan_hz = board::kPlanHz;
    std::uint32_t setpoint_hz = board::kSetpointHz;
    std::uint32_t health_hz = board::kHealthHz;
    std::uint32_t link_budget_us = board::kLinkBudgetUs;
    std::uint32_t sense_budget_us = board::kSenseBudgetUs;
    std::uint32_t plan_budget_us = board::kPlanBudgetUs;
    std::uint32_t setpoint_budget_us = board::kSetpointBudgetUs;
    std::uint32_t health_budget_us = board::kHealthBudgetUs;
};

inline constexpr std::size_t kFlightTasks = 5;
inline constexpr std::size_t kDetectionsPerPoll = 16;
// Vehicle states buffered for the planning lane: 1.28 s of the link task at 200 Hz.
inline constexpr std::size_t kLaneInputs = 256;

// The one task table: names, lanes and priorities here, rates and budgets from `r`.
// Tasks are given in table order: link, setpoint, plan, sense, health.
inline std::array<sched::TaskSpec, kFlightTasks> flight_task_table(
    const TaskRates& r, const std::array<sched::Task*, kFlightTasks>& tasks) {
    return {{
        {"link", tasks[0], r.link_hz, r.link_budget_us, 0, sched::kControlLane},
        {"setpoint", tasks[1], r.setpoint_hz, r.setpoint_budget_us, 1, sched::kControlLane},
        {"plan", tasks[2], r.plan_hz, r.plan_budget_us, 2, sched::kPlanningLane},
        {"sense", tasks[3], r.sense_hz, r.sense_budget_us, 3, sched::kPlanningLane},
        {"health", tasks[4], r.health_hz, r.health_budget_us, 4, sched::kControlLane},
    }};
}
// Declared budget per tick of each lane: the control lane has the tick; the planning lane the
// shortest time between two plan releases (the plan period rounded down to whole ticks: at
// 15 Hz on a 5 ms tick, 65 ms). A plan stitches tracker_replan_latency_s after its release, no
// later than that gap (CommittedTrajectory holds the active and one next trajectory, so the next
// plan must find its predecessor started) and no earlier than sense + plan can take (it is
// published when done).
inline std::array<std::uint32_t, sched::kMaxLanes> flight_lane_budgets(const TaskRates& r) {
    const std::uint32_t tick_us = 1'000'000 / r.link_hz;
    return {tick_us, (1'000'000 / r.plan_hz) / tick_us * tick_us};
}
// The tracker_replan_latency_s the task table allows, in seconds: {earliest, latest}.
inline std::array<double, 2> replan_latency_window(const TaskRates& r) {
    return {(static_cast<double>(r.sense_budget_us) + r.plan_budget_us) * 1e-6,
            flight_lane_budgets(r)[sched::kPlanningLane] * 1e-6};
}

template <typename Caps>
class FlightStack {
  public:
    using TrackerType = Tracker<Caps>;

    // `depth` and `log` may be null (no depth camera: the map stays as it is).
    FlightStack(const hal::Clock& clock, hal::AutopilotLink& link, hal::TargetCameras& cameras,
                hal::DepthCamera* depth, hal::Log* log)
        : clock_(clock),
          link_(link),
          cameras_(cameras),
          depth_(depth),
          log_(log),
          scheduler_(clock),
          link_task_(*this),
          sense_task_(*this),
          plan_task_(*this),
          setpoint_task_(*this),
          health_task_(*this) {}
    FlightStack(const FlightStack&) = delete;
    FlightStack& operator=(const FlightStack&) = delete;

    Status configure(const TrackerConfig& config, const TaskRates& rates = TaskRates()) {
        if (tracker_.configure(config) != Status::kOk) return Status::kInvalidArgument;
        if (rates.link_hz == 0 || rates.plan_hz == 0) return Status::kInvalidArgument;
        // The planning lane's tasks must both fit between two plan releases, and the stitch
        // point lies between what they may take and that gap (flight_lane_budgets()).
        if (rates.link_hz > 1'000'000 || rates.plan_hz > rates.link_hz)
            return Status::kInvalidArgument;
        const std::array<std::uint32_t, sched::kMaxLanes> lanes = flight_lane_budgets(rates);
        const double planning_us = std::uint64_t{rates.sense_budget_us} + rates.plan_budget_us;
        const double latency_us = config.replan_latency_s * 1e6;
        if (planning_us > lanes[1] || latency_us < planning_us - 0.5 ||
            latency_us > lanes[1] + 0.5) {
            return Status::kInvalidArgument;
        }
        generator_.configure(config);
        table_ = flight_task_table(
            rates, {&link_task_, &setpoint_task_, &plan_task_, &sense_task_, &health_task_});
        return scheduler_.configure(table_.data(), table_.size(), rates.link_hz, lanes);
    }

    // One tick of both lanes at the clock's time, in one thread. What was given to tracker()
    // directly since the last tick (commands, an external prediction) is published first, as
    // the setpoint would have seen it.
    void tick() {
        publish();
        scheduler_.tick();
    }
    // One tick of one lane (sched::kControlLane or kPlanningLane), each from its own thread.
    // With lanes in threads, tracker() belongs to the planning lane: give commands through
    // queue_command().
    void tick_lane(std::uint8_t lane) { scheduler_.tick_lane(lane); }
    // Any thread but the planning lane's; applied at the planning lane's next task. False when
    // the queue is full.
    bool queue_command(TrackerCommand command) { return commands_.push(command); }

    TrackerType& tracker() { return tracker_; }
    const TrackerType& tracker() const { return tracker_; }
    const sched::SchedulerBase& scheduler() const { return scheduler_; }
    // Stage and task times measured on `stopwatch` (the wall clock under a lockstep clock).
    void set_stopwatch(const hal::Clock* stopwatch) {
        tracker_.set_stopwatch(stopwatch);
        scheduler_.set_stopwatch(stopwatch);
    }
    void set_observer(CycleObserver* observer) { observer_ = observer; }
    std::uint64_t setpoint_send_failures() const { return setpoint_failures_; }
    std::uint64_t command_failures() const { return command_failures_; }
    std::uint64_t setpoints() const { return generator_.setpoints(); }
    // Exchange losses (a stalled planning lane): vehicle states and requests that did not fit.
    std::uint64_t lane_inputs_dropped() const { return lane_inputs_.dropped(); }
    std::uint64_t requests_dropped() const { return requests_.dropped(); }

  private:
    template <void (FlightStack::*Run)(Timestamp)>
    class Bound final : public sched::Task {
      public:
        explicit Bound(FlightStack& owner) : owner_(owner) {}
        void run(Timestamp now) override { (owner_.*Run)(now); }

      private:
        FlightStack& owner_;
    };

    struct LaneInput {
        Timestamp tick;
        bool has_state = false;
        hal::VehicleState state;
        hal::LinkHealth health;
    };
    struct Request {
        hal::AutopilotCommand command;
        double value;
    };

    // --- control lane ----------------------------------------------------------------------
    void run_link(Timestamp now) {
        LaneInput input;
        input.tick = now;
        input.has_state = link_.poll_state(input.state);
        input.health = link_.health();
        if (input.has_state) generator_.on_vehicle_state(input.state);
        (void)lane_inputs_.push(input);  // a full queue counts the drop
    }
    void run_setpoint(Timestamp now) {
        (void)snapshots_.take();
        hal::Setpoint setpoint;
        if (generator_.make(now, snapshots_.front(), setpoint) &&
            link_.send_setpoint(setpoint) != Status::kOk) {
            ++setpoint_failures_;
        }
    }
    void run_health(Timestamp) {
        Request request;
        while (requests_.pop(request)) {
            if (link_.command(request.command, request.value) != Status::kOk) ++command_failures_;
        }
    }

    // --- planning lane ---------------------------------------------------------------------
    // What the control lane read up to this task's release, in order; then queued commands.
    void take_inputs(Timestamp now) {
        for (const LaneInput* in = lane_inputs_.peek(); in != nullptr && in->tick <= now;
             in = lane_inputs_.peek()) {
            if (in->has_state) tracker_.on_vehicle_state(in->state);
            tracker_.on_link_health(in->health, in->tick);
            LaneInput done;
            (void)lane_inputs_.pop(done);
        }
        TrackerCommand command;
        while (commands_.pop(command)) (void)tracker_.command(command);
    }
    // The snapshot for the setpoint stream and the requests for the health task.
    void publish() {
        tracker_.publish(snapshots_.back());
        snapshots_.publish();
        Request request;
        while (tracker_.pop_request(request.command, request.value)) (void)requests_.push(request);
    }
    void run_sense(Timestamp now) {
        take_inputs(now);
        if (depth_ != nullptr) {
            map::DepthFrame frame;
            if (depth_->poll(frame)) tracker_.on_depth_frame(frame);
        }
        detections_.clear();
        cameras_.poll(detections_);
        for (const hal::TargetDetection& d : detections_) {
            const Result<Eigen::Isometry3d> extrinsic = cameras_.extrinsic(d.camera_id);
            if (extrinsic.ok()) tracker_.on_detection(d, extrinsic.value());
        }
        publish();
    }
    void run_plan(Timestamp now) {
        take_inputs(now);
        const TrackerState before = tracker_.state();
        const CycleStatus& status = tracker_.plan_cycle(now);
        if (observer_ != nullptr) observer_->on_cycle(status);
        if (status.state != before && log_ != nullptr) {
            char line[96];
            describe_transition(before, status.state, status.reason, line, sizeof line);
            log_->write(hal::LogLevel::kInfo, line);
        }
        publish();
    }

    const hal::Clock& clock_;
    hal::AutopilotLink& link_;
    hal::TargetCameras& cameras_;
    hal::DepthCamera* depth_;
    hal::Log* log_;
    CycleObserver* observer_ = nullptr;
    TrackerType tracker_;
    sched::Scheduler<kFlightTasks> scheduler_;
    Bound<&FlightStack::run_link> link_task_;
    Bound<&FlightStack::run_sense> sense_task_;
    Bound<&FlightStack::run_plan> plan_task_;
    Bound<&FlightStack::run_setpoint> setpoint_task_;
    Bound<&FlightStack::run_health> health_task_;
    std::array<sched::TaskSpec, kFlightTasks> table_{};
    SetpointGenerator<Caps::kTrajectoryPieces> generator_;
    SpscQueue<LaneInput, kLaneInputs> lane_inputs_;
    LatestValue<typename TrackerType::Snapshot> snapshots_;
    SpscQueue<Request, 16> requests_;
    SpscQueue<TrackerCommand, 8> commands_;
    StaticVector<hal::TargetDetection, kDetectionsPerPoll> detections_;
    std::uint64_t setpoint_failures_ = 0;
    std::uint64_t command_failures_ = 0;
};

}  // namespace kestrel::tracker
