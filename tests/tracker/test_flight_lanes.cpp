// The two scheduler lanes of the flight stack: the control lane keeps streaming setpoints from
// the last published snapshot while the planning lane is busy, and the planning lane catches up
// on every vehicle state it missed, in order, when it runs again.
#include <gtest/gtest.h>

#include <functional>

#include "alloc_guard.hpp"
#include "tracker_harness.hpp"

namespace kestrel::tracker::test {
namespace {

TEST(FlightLanes, SetpointsKeepFlowingFromTheLastPlanWhileThePlanningLaneStalls) {
    Harness h;
    start_tracking(h);
    const std::uint64_t cycles = h.tracker().counters().cycles;
    const std::uint64_t setpoints = h.link().setpoints_sent();
    hal::Setpoint last = h.link().setpoints().back();
    h.planning_stalled = true;
    double largest_step = 0.0;
    const std::function<void()> each_tick = [&]() {
        const hal::Setpoint& s = h.link().setpoints().back();
        largest_step = std::max(largest_step, (s.position - last.position).norm());
        last = s;
    };
    {
        // The control lane on its own, as its thread runs it, allocates nothing.
        kestrel::test::NoHeapScope guard("control lane");
        h.run(0.3, each_tick);
    }
    EXPECT_EQ(h.tracker().counters().cycles, cycles) << "no plan ran";
    EXPECT_EQ(h.link().setpoints_sent() - setpoints, 15u) << "50 Hz for 0.3 s";
    // Along the committed trajectory: at most v_max x one setpoint period per step.
    EXPECT_LT(largest_step, 4.5 * 0.02 + 1e-6);
    EXPECT_GT(largest_step, 0.0) << "the vehicle kept moving with the target";

    h.planning_stalled = false;
    const TaskRates rates;
    h.run(1.0 / rates.plan_hz + 0.01);  // a plan and a sense run at least
    EXPECT_GE(h.tracker().vehicle().stamp.seconds(), h.time() - 1.0 / rates.sense_hz - 0.006)
        << "the states the control lane read reached the tracker";
    EXPECT_GT(h.tracker().counters().cycles, cycles);
    EXPECT_EQ(h.stack().lane_inputs_dropped(), 0u);
    h.run(2.0);
    EXPECT_EQ(h.tracker().state(), TrackerState::kTracking);
}

TEST(FlightLanes, AStallLongerThanTheStateQueueDropsAndCountsStatesAndRecovers) {
    Harness h;
    start_tracking(h);
    h.planning_stalled = true;
    h.run(2.0);  // 400 states into a queue of kLaneInputs (256)
    // The queue may hold a few states from before the stall (read since the last planning task).
    EXPECT_GE(h.stack().lane_inputs_dropped(), 400u - kLaneInputs);
    EXPECT_LE(h.stack().lane_inputs_dropped(), 400u - kLaneInputs + 10u);
    h.planning_stalled = false;
    h.run(3.0);
    EXPECT_GE(h.tracker().vehicle().stamp.seconds(), h.time() - 1.0 / TaskRates().sense_hz - 0.006);
    EXPECT_TRUE(h.tracker().state() == TrackerState::kTracking ||
                h.tracker().state() == TrackerState::kRelocating)
        << to_string(h.tracker().state());
}

// The lanes in two threads: the operator's command crosses to the planning lane, its requests
// back to the control lane, and the vehicle arms, enters offboard and climbs on the stream.
TEST(FlightLanes, TakeOffWithTheLanesInTwoThreadsThreaded) {
    Harness h;
    h.detections_on = false;
    ASSERT_TRUE(h.stack().queue_command(TrackerCommand::kStartTracking));
    h.run_threaded(5.0);
    EXPECT_TRUE(h.vehicle().armed);
    EXPECT_EQ(h.vehicle().mode, hal::FlightMode::kOffboard);
    EXPECT_GT(h.vehicle().position.z(), 1.0) << "climbed towards the take-off height";
    EXPECT_EQ(h.tracker().state(), TrackerState::kWaitForTarget);
    EXPECT_GT(h.stack().setpoints(), 100u);
    EXPECT_GT(h.stack().scheduler().tick_stats(sched::kPlanningLane).ticks, 0u);
    EXPECT_EQ(h.stack().lane_inputs_dropped(), 0u);
    EXPECT_EQ(h.stack().requests_dropped(), 0u);
}

TEST(FlightLanes, TheTaskTablePutsShortTasksInTheControlLaneAndChecksThePlanningDeadline) {
    TaskRates rates;
    sched::Task* none = nullptr;
    const auto table = flight_task_table(rates, {none, none, none, none, none});
    for (const sched::TaskSpec& t : table) {
        const bool planning = std::string(t.name) == "plan" || std::string(t.name) == "sense";
        EXPECT_EQ(t.lane, planning ? sched::kPlanningLane : sched::kControlLane) << t.name;
    }
    // Sense and plan must fit in the plan period together.
    rates.plan_budget_us = 1'000'000 / rates.plan_hz;
    Harness h;
    EXPECT_EQ(h.stack().configure(test_config(), rates), Status::kInvalidArgument);
    // A plan must stitch no earlier than sense + plan may take...
    TrackerConfig config = test_config();
    config.replan_latency_s = 0.5 / TaskRates().plan_hz;
    EXPECT_EQ(h.stack().configure(config), Status::kInvalidArgument);
    // ... and no later than the next plan's release, which must find it started.
    config.replan_latency_s = 1.2 / TaskRates().plan_hz;
    EXPECT_EQ(h.stack().configure(config), Status::kInvalidArgument);
    // 15 Hz on a 5 ms tick: releases 65 or 70 ms apart, so the lane has 65 ms.
    TaskRates fifteen;
    fifteen.plan_hz = 15;
    EXPECT_EQ(flight_lane_budgets(fifteen)[sched::kPlanningLane], 65000u);
    EXPECT_EQ(h.stack().configure(test_config()), Status::kOk);
}

}  // namespace
}  // namespace kestrel::tracker::test
