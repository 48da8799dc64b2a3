#include "sched/scheduler.hpp"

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
                                std::uint32_t tick_budget_us) {
    if (table == nullptr || count > capacity_ || tick_hz == 0 || tick_hz > 1'000'000) {
        return Status::kInvalidArgument;
    }
    const std::uint32_t period_us = 1'000'000 / tick_hz;
    const std::uint32_t budget = tick_budget_us == 0 ? period_us : tick_budget_us;
    for (std::size_t i = 0; i < count; ++i) {
        const TaskSpec& t = table[i];
        if (t.task == nullptr || t.rate_hz == 0 || t.rate_hz > tick_hz || t.budget_us > budget) {
            return Status::kInvalidArgument;
        }
    }
    count_ = count;
    tick_period_ = Duration::from_us(period_us);
    tick_budget_us_ = budget;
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
    started_ = false;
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
    tick_stats_ = TickStats{};
}

void SchedulerBase::tick() {
    const Timestamp now = clock_.now();
    const Timestamp tick_start = stopwatch().now();
    if (!started_) {
        // Every task is due on the first tick; phases then follow from the rates alone.
        for (std::size_t i = 0; i < count_; ++i) next_due_[i] = now;
        started_ = true;
    }
    std::int64_t remaining_us = tick_budget_us_;
    for (std::size_t k = 0; k < count_; ++k) {
        const std::size_t i = order_[k];
        const TaskSpec& spec = specs_[i];
        TaskStats& stats = stats_[i];
        if (now < next_due_[i]) continue;
        if (static_cast<std::int64_t>(spec.budget_us) > remaining_us) {
            ++stats.slips;
            continue;
        }
        remaining_us -= spec.budget_us;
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
    ++tick_stats_.ticks;
    const std::int64_t tick_elapsed = (stopwatch().now() - tick_start).us();
    if (tick_elapsed > tick_stats_.max_tick_us) tick_stats_.max_tick_us = tick_elapsed;
    if (tick_elapsed > tick_period_.us()) ++tick_stats_.tick_overruns;
}

}  // namespace kestrel::sched
