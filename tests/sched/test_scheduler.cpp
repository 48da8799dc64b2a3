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

// Lanes: a long planning task fits its own lane's budget (the plan period) and never takes
// the control lane's tick; each lane can be ticked on its own, by its own thread.
TEST(SchedulerLanes, EachLaneAdmitsAgainstItsOwnBudget) {
    hal::ManualClock clock;
    RecordingTask link(clock, 'l'), plan(clock, 'p'), sense(clock, 's');
    const TaskSpec table[] = {{"link", &link, 200, 4000, 0, kControlLane},
                              {"plan", &plan, 20, 30000, 1, kPlanningLane},
                              {"sense", &sense, 30, 20000, 2, kPlanningLane}};
    Scheduler<3> s(clock);
    // Without a planning-lane budget the plan could never run.
    EXPECT_EQ(s.configure(table, 3, kTickHz), Status::kInvalidArgument);
    ASSERT_EQ(s.configure(table, 3, kTickHz, {0, 50000}), Status::kOk);
    EXPECT_EQ(s.lane_budget_us(kControlLane), 5000u);
    EXPECT_EQ(s.lane_budget_us(kPlanningLane), 50000u);
    run_ticks(s, clock, 200, Timestamp());  // 1 s
    EXPECT_EQ(link.runs, 200);
    EXPECT_EQ(plan.runs, 20);
    EXPECT_NEAR(sense.runs, 30, 1);
    for (std::size_t i = 0; i < s.task_count(); ++i) EXPECT_EQ(s.stats(i).slips, 0u);
    // A planning task over its lane's budget is refused too.
    const TaskSpec too_long[] = {{"plan", &plan, 20, 60000, 1, kPlanningLane}};
    EXPECT_EQ(s.configure(too_long, 1, kTickHz, {0, 50000}), Status::kInvalidArgument);
    const TaskSpec no_lane[] = {{"x", &plan, 20, 10, 1, 2}};
    EXPECT_EQ(s.configure(no_lane, 1, kTickHz), Status::kInvalidArgument);
}

TEST(SchedulerLanes, TickingOneLaneRunsOnlyItsTasksOnTheirOwnGrid) {
    hal::ManualClock clock;
    StaticVector<char, 4096> log;
    RecordingTask control(clock, 'c', &log), planning(clock, 'p', &log);
    const TaskSpec table[] = {{"control", &control, 200, 100, 0, kControlLane},
                              {"planning", &planning, 100, 100, 1, kPlanningLane}};
    Scheduler<2> s(clock);
    ASSERT_EQ(s.configure(table, 2, kTickHz), Status::kOk);
    for (int i = 0; i < 4; ++i) {
        clock.set(Timestamp() + s.tick_period() * i);
        s.tick_lane(kControlLane);
    }
    EXPECT_EQ(std::string(log.begin(), log.end()), "cccc");
    // The planning lane starts its grid at its own first tick, not the control lane's.
    clock.set(Timestamp() + s.tick_period() * 4);
    s.tick_lane(kPlanningLane);
    clock.set(Timestamp() + s.tick_period() * 5);
    s.tick_lane(kPlanningLane);
    clock.set(Timestamp() + s.tick_period() * 6);
    s.tick_lane(kPlanningLane);
    EXPECT_EQ(std::string(log.begin(), log.end()), "ccccpp");
    EXPECT_EQ(s.stats(1).skipped_periods, 0u);
    EXPECT_EQ(s.tick_stats(kControlLane).ticks, 4u);
    EXPECT_EQ(s.tick_stats(kPlanningLane).ticks, 3u);
}

// The planning lane's tick is late only past its budget, not past the 5 ms tick.
TEST(SchedulerLanes, APlanningTickIsAnOverrunOnlyPastItsLaneBudget) {
    hal::ManualClock clock;
    RecordingTask plan(clock, 'p', nullptr, Duration::from_ms(20));
    const TaskSpec table[] = {{"plan", &plan, 20, 30000, 0, kPlanningLane}};
    Scheduler<1> s(clock);
    ASSERT_EQ(s.configure(table, 1, kTickHz, {0, 50000}), Status::kOk);
    for (int i = 0; i < 20; ++i) {
        clock.set(Timestamp() + s.tick_period() * (10 * i));
        s.tick_lane(kPlanningLane);
    }
    EXPECT_EQ(plan.runs, 20);
    EXPECT_EQ(s.tick_stats(kPlanningLane).tick_overruns, 0u);
    EXPECT_EQ(s.tick_stats(kPlanningLane).max_tick_us, 20000);
    EXPECT_EQ(s.stats(0).overruns, 0u);
}

}  // namespace
}  // namespace kestrel::sched
