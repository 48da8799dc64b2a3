// The flight software as one object: the tracker, the hardware it talks to, and the static task
// table the scheduler runs. The flight binary, the simulator and the HIL all build this same
// object over their own implementations of the hal interfaces.
//
// Tasks (rates and declared budgets from the board, table in make_table()):
//   link      poll the vehicle state and link health into the tracker
//   sense     depth frames into the map, target detections into the predictor
//   plan      the tracker's planning cycle
//   setpoint  sample the committed trajectory and send it
//   health    forward the tracker's autopilot requests; report state changes
#pragma once

#include <array>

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
        make_table(rates);
        return scheduler_.configure(table_.data(), table_.size(), rates.link_hz);
    }

    // One scheduler tick at the clock's time.
    void tick() { scheduler_.tick(); }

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

  private:
    template <void (FlightStack::*Run)(Timestamp)>
    class Bound final : public sched::Task {
      public:
        explicit Bound(FlightStack& owner) : owner_(owner) {}
        void run(Timestamp now) override { (owner_.*Run)(now); }

      private:
        FlightStack& owner_;
    };

    // The one task table.
    void make_table(const TaskRates& r) {
        table_ = {{
            {"link", &link_task_, r.link_hz, r.link_budget_us, 0},
            {"setpoint", &setpoint_task_, r.setpoint_hz, r.setpoint_budget_us, 1},
            {"plan", &plan_task_, r.plan_hz, r.plan_budget_us, 2},
            {"sense", &sense_task_, r.sense_hz, r.sense_budget_us, 3},
            {"health", &health_task_, r.health_hz, r.health_budget_us, 4},
        }};
    }

    void run_link(Timestamp now) {
        hal::VehicleState state;
        if (link_.poll_state(state)) tracker_.on_vehicle_state(state);
        tracker_.on_link_health(link_.health(), now);
    }
    void run_sense(Timestamp) {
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
    }
    void run_plan(Timestamp now) {
        const TrackerState before = tracker_.state();
        const CycleStatus& status = tracker_.plan_cycle(now);
        if (observer_ != nullptr) observer_->on_cycle(status);
        if (status.state != before && log_ != nullptr) {
            char line[96];
            describe_transition(before, status.state, status.reason, line, sizeof line);
            log_->write(hal::LogLevel::kInfo, line);
        }
    }
    void run_setpoint(Timestamp now) {
        hal::Setpoint setpoint;
        if (tracker_.make_setpoint(now, setpoint) && link_.send_setpoint(setpoint) != Status::kOk) {
            ++setpoint_failures_;
        }
    }
    void run_health(Timestamp) {
        hal::AutopilotCommand command;
        double value = 0.0;
        while (tracker_.pop_request(command, value)) {
            if (link_.command(command, value) != Status::kOk) ++command_failures_;
        }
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
    StaticVector<hal::TargetDetection, kDetectionsPerPoll> detections_;
    std::uint64_t setpoint_failures_ = 0;
    std::uint64_t command_failures_ = 0;
};

}  // namespace kestrel::tracker
