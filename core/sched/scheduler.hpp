// The fixed-rate static scheduler. One table lists every task with its rate, declared time
// budget, priority and lane. Each tick runs the tasks that are due, in priority order, admitting
// a task only while its declared budget fits in what is left of its lane's declared budget for
// the tick (as ArduPilot's scheduler does); a due task that does not fit slips to the next tick
// and is counted. Admission uses declared budgets, never measured time, so the schedule is the
// same on every machine and under a simulated clock. Measured times feed the reports only.
//
// Lanes: the control lane (0) holds the short tasks that must run every tick; the planning lane
// (1) holds the long ones, whose budget is their deadline, many ticks long. tick() runs both in
// one thread (the lockstep simulator, tests); tick_lane() runs one, so each lane can have its own
// thread on a flight computer and a long plan never delays a setpoint.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "base/status.hpp"
#include "base/time.hpp"
#include "hal/clock.hpp"

namespace kestrel::sched {

class Task {
  public:
    virtual void run(Timestamp now) = 0;

  protected:
    ~Task() = default;
};

struct TaskSpec {
    const char* name;
    Task* task;
    std::uint32_t rate_hz;    // 1 .. tick rate
    std::uint32_t budget_us;  // declared worst-case execution time
    std::uint8_t priority;    // lower runs first; ties keep table order
    std::uint8_t lane = 0;    // kControlLane or kPlanningLane
};

inline constexpr std::size_t kMaxLanes = 2;
inline constexpr std::uint8_t kControlLane = 0;
inline constexpr std::uint8_t kPlanningLane = 1;

// Lateness histogram buckets, in ticks late: 0, 1, 2-3, 4-7, 8 or more.
inline constexpr std::size_t kLatenessBuckets = 5;

struct TaskStats {
    std::uint64_t runs = 0;
    std::uint64_t slips = 0;            // due but not admitted in a tick (budget did not fit)
    std::uint64_t overruns = 0;         // measured time above the declared budget
    std::uint64_t skipped_periods = 0;  // whole periods lost while the task could not run
    std::int64_t total_us = 0;
    std::int64_t max_us = 0;
    std::array<std::uint64_t, kLatenessBuckets> lateness{};  // by ticks between due and run
    double mean_us() const {
        return runs ? static_cast<double>(total_us) / static_cast<double>(runs) : 0.0;
    }
};

struct TickStats {
    std::uint64_t ticks = 0;
    std::uint64_t tick_overruns = 0;  // measured tick time above the tick period
    std::int64_t max_tick_us = 0;
};

class SchedulerBase {
  public:
    SchedulerBase(const SchedulerBase&) = delete;
    SchedulerBase& operator=(const SchedulerBase&) = delete;

    // Validates and installs the table. Each lane's declared budget per tick defaults to the tick
    // period (0). kInvalidArgument: a null task, a rate of 0 or above the tick rate, a task whose
    // budget exceeds its lane's budget (it could never run), a lane out of range, or more tasks
    // than the capacity.
    Status configure(const TaskSpec* table, std::size_t count, std::uint32_t tick_hz,
                     const std::array<std::uint32_t, kMaxLanes>& lane_budget_us = {});

    // Runs one tick at the clock's current time: every due task that fits, in priority order.
    void tick();
    // The same for the tasks of one lane only (each lane's thread calls it for its own lane).
    void tick_lane(std::uint8_t lane);
    // Execution times are measured on this clock (default: the scheduling clock). Under a
    // lockstep clock, give it the wall clock so overruns still mean something; scheduling
    // decisions never read it.
    void set_stopwatch(const hal::Clock* stopwatch) { stopwatch_ = stopwatch; }

    std::size_t task_count() const { return count_; }
    const TaskSpec& spec(std::size_t i) const;
    const TaskStats& stats(std::size_t i) const;
    const TickStats& tick_stats(std::uint8_t lane = kControlLane) const {
        return tick_stats_[lane < kMaxLanes ? lane : 0];
    }
    std::uint32_t lane_budget_us(std::uint8_t lane) const {
        return lane_budget_us_[lane < kMaxLanes ? lane : 0];
    }
    Duration tick_period() const { return tick_period_; }
    void reset_stats();

  protected:
    SchedulerBase(const hal::Clock& clock, TaskSpec* specs, TaskStats* stats, Timestamp* next_due,
                  std::size_t* order, std::size_t capacity)
        : clock_(clock),
          specs_(specs),
          stats_(stats),
          next_due_(next_due),
          order_(order),
          capacity_(capacity) {}
    ~SchedulerBase() = default;

  private:
    static constexpr int kAllLanes = -1;
    void run_tick(int lane);
    const hal::Clock& stopwatch() const { return stopwatch_ != nullptr ? *stopwatch_ : clock_; }

    const hal::Clock& clock_;
    const hal::Clock* stopwatch_ = nullptr;
    TaskSpec* specs_;
    TaskStats* stats_;
    Timestamp* next_due_;
    std::size_t* order_;  // task indices by priority
    std::size_t capacity_;
    std::size_t count_ = 0;
    Duration tick_period_ = Duration::from_ms(5);
    std::array<std::uint32_t, kMaxLanes> lane_budget_us_{};
    std::array<bool, kMaxLanes> lane_started_{};
    std::array<TickStats, kMaxLanes> tick_stats_{};
};

namespace detail {
// Constructed before SchedulerBase, which is handed pointers into it.
template <std::size_t MaxTasks>
struct SchedulerTables {
    std::array<TaskSpec, MaxTasks> spec_table{};
    std::array<TaskStats, MaxTasks> stats_table{};
    std::array<Timestamp, MaxTasks> due_table{};
    std::array<std::size_t, MaxTasks> order_table{};
};
}  // namespace detail

template <std::size_t MaxTasks>
class Scheduler : private detail::SchedulerTables<MaxTasks>, public SchedulerBase {
    using Tables = detail::SchedulerTables<MaxTasks>;

  public:
    explicit Scheduler(const hal::Clock& clock)
        : Tables(),
          SchedulerBase(clock, Tables::spec_table.data(), Tables::stats_table.data(),
                        Tables::due_table.data(), Tables::order_table.data(), MaxTasks) {}
};

}  // namespace kestrel::sched
