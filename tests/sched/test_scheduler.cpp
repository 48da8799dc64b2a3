#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "alloc_guard.hpp"
#include "base/static_vector.hpp"
#include "hal/clock.hpp"
#include "sched/scheduler.hpp"

namespace kestrel::sched {
namespace {

// Records when it ran and, optionally, pretends to take `cost` of simulated time.
class RecordingTask final : public Task {
  public:
    RecordingTask(hal::ManualClock& clock, char id, StaticVector<char, 4096>* log = nullptr,
                  Duration cost = Duration())
        : clock_(clock), id_(id), log_(log), cost_(cost) {}
    void run(Timestamp now) override {
        last_run = now;
        ++runs;
        if (log_ != nullptr) (void)log_->push_back(id_);
        clock_.advance(cost_);
    }
    Timestamp last_run;
    int runs = 0;

  private:
    hal::ManualClock& clock_;
    char id_;
    StaticVector<char, 4096>* log_;
    Duration cost_;
};

constexpr std::uint32_t kTickHz = 200;

// Lockstep: the test advances time by exactly one tick period per tick.
void run_ticks(SchedulerBase& s, hal::ManualClock& clock, int ticks, Timestamp start) {
    for (int i = 0; i < ticks; ++i) {
        clock.set(start + s.tick_period() * i);
        s.tick();
    }
}

TEST(Scheduler, RunsEveryTaskAtItsRate) {
    hal::ManualClock clock;
    RecordingTask link(clock, 'l'), sense(clock, 's'), plan(clock, 'p'), setpoint(clock, 'o'),
        health(clock, 'h'), heartbeat(clock, 'b');
    const TaskSpec table[] = {
        {"link", &link, 200, 300, 0},    {"sense", &sense, 30, 800, 1},
        {"plan", &plan, 20, 1500, 2},    {"setpoint", &setpoint, 50, 100, 1},
        {"health", &health, 10, 100, 3}, {"heartbeat", &heartbeat, 1, 50, 4},
    };
    Scheduler<8> s(clock);
    ASSERT_EQ(s.configure(table, 6, kTickHz), Status::kOk);
    run_ticks(s, clock, 2000, Timestamp::from_seconds(1.0));  // 10 s
    EXPECT_EQ(link.runs, 2000);
    EXPECT_EQ(setpoint.runs, 500);
    EXPECT_EQ(plan.runs, 200);
    EXPECT_EQ(health.runs, 100);
    EXPECT_EQ(heartbeat.runs, 10);
    EXPECT_NEAR(sense.runs, 300, 1);  // 33 333 us period on a 5 000 us tick grid
    for (std::size_t i = 0; i < s.task_count(); ++i) {
        EXPECT_EQ(s.stats(i).slips, 0u) << s.spec(i).name;
        EXPECT_EQ(s.stats(i).overruns, 0u) << s.spec(i).name;
    }
    EXPECT_EQ(s.tick_stats().ticks, 2000u);
}

TEST(Scheduler, RunsDueTasksInPriorityOrderKeepingTableOrderOnTies) {
    hal::ManualClock clock;
    StaticVector<char, 4096> log;
    RecordingTask a(clock, 'a', &log), b(clock, 'b', &log), c(clock, 'c', &log),
        d(clock, 'd', &log);
    const TaskSpec table[] = {
        {"a", &a, 200, 10, 3}, {"b", &b, 200, 10, 1}, {"c", &c, 200, 10, 3}, {"d", &d, 200, 10, 0}};
    Scheduler<4> s(clock);
    ASSERT_EQ(s.configure(table, 4, kTickHz), Status::kOk);
    run_ticks(s, clock, 2, Timestamp());
    EXPECT_EQ(std::string(log.begin(), log.end()), "dbacdbac");
}

TEST(Scheduler, CountsOverrunsFromMeasuredTime) {
    hal::ManualClock clock;
    RecordingTask slow(clock, 's', nullptr, Duration::from_us(900));
    RecordingTask fast(clock, 'f', nullptr, Duration::from_us(100));
    const TaskSpec table[] = {{"slow", &slow, 20, 500, 0}, {"fast", &fast, 200, 200, 1}};
    Scheduler<2> s(clock);
    ASSERT_EQ(s.configure(table, 2, kTickHz), Status::kOk);
    run_ticks(s, clock, 200, Timestamp());  // 1 s
    EXPECT_EQ(s.stats(0).runs, 20u);
    EXPECT_EQ(s.stats(0).overruns, 20u);
    EXPECT_EQ(s.stats(0).max_us, 900);
    EXPECT_DOUBLE_EQ(s.stats(0).mean_us(), 900.0);
    EXPECT_EQ(s.stats(1).overruns, 0u);
    EXPECT_EQ(s.stats(1).runs, 200u);
    // Measured time never changes admission: the schedule is that of the declared budgets.
    EXPECT_EQ(s.stats(0).slips + s.stats(1).slips, 0u);
}

// Two 100 Hz tasks whose declared budgets do not fit one 5 ms tick together: the lower
// priority one slips to the next tick, every time, and still runs at its rate.
TEST(Scheduler, TaskThatDoesNotFitSlipsToTheNextTick) {
    hal::ManualClock clock;
    RecordingTask first(clock, '1'), second(clock, '2');
    const TaskSpec table[] = {{"first", &first, 100, 3000, 0}, {"second", &second, 100, 3000, 1}};
    Scheduler<2> s(clock);
    ASSERT_EQ(s.configure(table, 2, kTickHz), Status::kOk);
    run_ticks(s, clock, 200, Timestamp());
    EXPECT_EQ(first.runs, 100);
    EXPECT_EQ(s.stats(0).slips, 0u);
    EXPECT_EQ(second.runs, 100);
    EXPECT_EQ(s.stats(1).slips, 100u);
    EXPECT_EQ(s.stats(1).lateness[1], 100u);  // always exactly one tick late
    EXPECT_EQ(s.stats(1).skipped_periods, 0u);
}

// A task that can never fit beside a higher-priority hog never runs, and every tick says so.
TEST(Scheduler, StarvedTaskIsCountedAsSlippingEveryTick) {
    hal::ManualClock clock;
    RecordingTask hog(clock, 'h'), starved(clock, 's');
    const TaskSpec table[] = {{"hog", &hog, 200, 4000, 0}, {"starved", &starved, 50, 2000, 1}};
    Scheduler<2> s(clock);
    ASSERT_EQ(s.configure(table, 2, kTickHz), Status::kOk);
    run_ticks(s, clock, 200, Timestamp());
    EXPECT_EQ(hog.runs, 200);
    EXPECT_EQ(starved.runs, 0);
    EXPECT_EQ(s.stats(1).slips, 200u);
}

TEST(Scheduler, RejectsTablesThatCannotWork) {
    hal::ManualClock clock;
    RecordingTask t(clock, 't');
    Scheduler<2> s(clock);
    const TaskSpec null_task[] = {{"x", nullptr, 10, 10, 0}};
    EXPECT_EQ(s.configure(null_task, 1, kTickHz), Status::kInvalidArgument);
    const TaskSpec too_fast[] = {{"x", &t, 400, 10, 0}};
    EXPECT_EQ(s.configure(too_fast, 1, kTickHz), Status::kInvalidArgument);
    const TaskSpec zero_rate[] = {{"x", &t, 0, 10, 0}};
    EXPECT_EQ(s.configure(zero_rate, 1, kTickHz), Status::kInvalidArgument);
    const TaskSpec never_fits[] = {{"x", &t, 10, 6000, 0}};
    EXPECT_EQ(s.configure(never_fits, 1, kTickHz), Status::kInvalidArgument);
    const TaskSpec three[] = {{"a", &t, 10, 1, 0}, {"b", &t, 10, 1, 0}, {"c", &t, 10, 1, 0}};
    EXPECT_EQ(s.configure(three, 3, kTickHz), Status::kInvalidArgument);
    EXPECT_EQ(s.configure(three, 2, kTickHz), Status::kOk);
}

TEST(Scheduler, TickingAllocatesNothing) {
    hal::ManualClock clock;
    RecordingTask a(clock, 'a'), b(clock, 'b');
    const TaskSpec table[] = {{"a", &a, 200, 100, 0}, {"b", &b, 20, 100, 1}};
    Scheduler<2> s(clock);
    ASSERT_EQ(s.configure(table, 2, kTickHz), Status::kOk);
    kestrel::test::NoHeapScope guard("scheduler tick");
    run_ticks(s, clock, 10000, Timestamp());
    EXPECT_EQ(a.runs, 10000);
}

}  // namespace
}  // namespace kestrel::sched
