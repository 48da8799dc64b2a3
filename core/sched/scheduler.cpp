#include "sched/scheduler.hpp"

#include <algorithm>

namespace kestrel::sched {

namespace {

std::size_t lateness_bucket(std::int64_t ticks_late) {
    if (ticks_late <= 0) return 0;
    if (ticks_late == 1) return 1;
    if (ticks_late < 4) return 2;
    if (ticks_late < 8) return 3;
    return 4;
}

}  // namespace

Status SchedulerBase::configure(const TaskSpec* table, std::size_t count, std::uint32_t tick_hz,
                                const std::array<std::uint32_t, kMaxLanes>& lane_budget_us) {
    if (table == nullptr || count > capacity_ || tick_hz == 0 || tick_hz > 1'000'000) {
        return Status::kInvalidArgument;
    }
    const std::uint32_t period_us = 1'000'000 / tick_hz;
    std::array<std::uint32_t, kMaxLanes> budgets{};
    for (std::size_t l = 0; l < kMaxLanes; ++l)
        budgets[l] = lane_budget_us[l] == 0 ? period_us : lane_budget_us[l];
    for (std::size_t i = 0; i < count; ++i) {
        const TaskSpec& t = table[i];
        if (t.task == nullptr || t.rate_hz == 0 || t.rate_hz > tick_hz || t.lane >= kMaxLanes ||
            t.budget_us > budgets[t.lane]) {
            return Status::kInvalidArgument;
        }
    }
    count_ = count;
    tick_period_ = Duration::from_us(period_us);
    lane_budget_us_ = budgets;
    for (std::size_t i = 0; i < count; ++i) {
        specs_[i] = table[i];
        order_[i] = i;
    }
    // Insertion sort by priority: stable, so equal priorities keep table order.
    for (std::size_t i = 1; i < count; ++i) {
        const std::size_t moving = order_[i];
        std::size_t j = i;
        while (j > 0 && specs_[order_[j - 1]].priority > specs_[moving].priority) {
            order_[j] = order_[j - 1];
            --j;
        }
        order_[j] = moving;
    }
    lane_started_ = {};
    reset_stats();
    return Status::kOk;
}

const TaskSpec& SchedulerBase::spec(std::size_t i) const {
    KESTREL_CHECK(i < count_);
    return specs_[i];
}

const TaskStats& SchedulerBase::stats(std::size_t i) const {
    KESTREL_CHECK(i < count_);
    return stats_[i];
}

void SchedulerBase::reset_stats() {
    for (std::size_t i = 0; i < count_; ++i) stats_[i] = TaskStats{};
    tick_stats_ = {};
}

void SchedulerBase::tick() { run_tick(kAllLanes); }

void SchedulerBase::tick_lane(std::uint8_t lane) {
    if (lane < kMaxLanes) run_tick(lane);
}

void SchedulerBase::run_tick(int lane) {
    const Timestamp now = clock_.now();
    const Timestamp tick_start = stopwatch().now();
    // Every task is due on its lane's first tick; phases then follow from the rates alone. Each
    // lane keeps its own flag, so two lanes ticked by two threads never write the same data.
    for (std::size_t l = 0; l < kMaxLanes; ++l) {
        if (lane != kAllLanes && static_cast<int>(l) != lane) continue;
        if (lane_started_[l]) continue;
        for (std::size_t i = 0; i < count_; ++i) {
            if (specs_[i].lane == l) next_due_[i] = now;
        }
        lane_started_[l] = true;
    }
    std::array<std::int64_t, kMaxLanes> remaining_us{};
    for (std::size_t l = 0; l < kMaxLanes; ++l) remaining_us[l] = lane_budget_us_[l];
    for (std::size_t k = 0; k < count_; ++k) {
        const std::size_t i = order_[k];
        const TaskSpec& spec = specs_[i];
        TaskStats& stats = stats_[i];
        if (lane != kAllLanes && spec.lane != lane) continue;
        if (now < next_due_[i]) continue;
        if (static_cast<std::int64_t>(spec.budget_us) > remaining_us[spec.lane]) {
            ++stats.slips;
            continue;
        }
        remaining_us[spec.lane] -= spec.budget_us;
        const std::int64_t ticks_late = (now - next_due_[i]).us() / tick_period_.us();
        ++stats.lateness[lateness_bucket(ticks_late)];

        const Timestamp start = stopwatch().now();
        spec.task->run(now);
        const std::int64_t elapsed = (stopwatch().now() - start).us();
        ++stats.runs;
        stats.total_us += elapsed;
        if (elapsed > stats.max_us) stats.max_us = elapsed;
        if (elapsed > static_cast<std::int64_t>(spec.budget_us)) ++stats.overruns;

        // Keep the task on its own grid; periods that passed while it could not run are lost
        // (and counted), never run back to back.
        const Duration period = Duration::from_us(1'000'000 / spec.rate_hz);
        next_due_[i] = next_due_[i] + period;
        while (next_due_[i] <= now) {
            next_due_[i] = next_due_[i] + period;
            ++stats.skipped_periods;
        }
    }
    // A lane on its own is late when its tick outlasts the lane's budget (the planning lane's
    // is many periods long); both lanes in one thread when the tick outlasts the period.
    TickStats& ticks =
        tick_stats_[lane == kAllLanes ? kControlLane : static_cast<std::size_t>(lane)];
    const std::int64_t limit_us =
        lane == kAllLanes ? tick_period_.us()
                          : std::max<std::int64_t>(tick_period_.us(),
                                                   lane_budget_us_[static_cast<std::size_t>(lane)]);
    ++ticks.ticks;
    const std::int64_t tick_elapsed = (stopwatch().now() - tick_start).us();
    if (tick_elapsed > ticks.max_tick_us) ticks.max_tick_us = tick_elapsed;
    if (tick_elapsed > limit_us) ++ticks.tick_overruns;
}

}  // namespace kestrel::sched
