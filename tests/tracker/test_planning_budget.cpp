// One planning cycle has one work budget: whatever plans the cycle tries share the hybrid A*'s
// expansions, the grid A*'s and the back-end's evaluations (PlanningPipeline::begin_cycle), so
// a cycle's worst case is one of each.
#include <gtest/gtest.h>

#include <memory>

#include "../search/search_test_support.hpp"
#include "tracker/planning_pipeline.hpp"
#include "tracker_harness.hpp"

namespace kestrel::tracker::test {
namespace {

using Pipeline = PlanningPipeline<SmallCapacities>;

TEST(PlanningBudget, ASecondPlanInOneCycleGetsOnlyWhatTheFirstLeft) {
    TrackerConfig config = test_config();
    // Fewer expansions than the search horizon needs (1.5 s of 0.3 s primitives): every search
    // ends on its budget.
    config.search.max_expansions = 3;
    auto pipeline = std::make_unique<Pipeline>();
    ASSERT_EQ(pipeline->configure(config), Status::kOk);
    const sim::World world = kestrel::test::empty_world();
    const kestrel::test::ConstantVelocityTarget target(Eigen::Vector3d(6.0, 0.0, 1.2),
                                                       Eigen::Vector3d(1.0, 0.0, 0.0));
    traj::KinematicState start;
    start.p = Eigen::Vector3d(0.0, 0.0, 1.2);
    auto out = std::make_unique<Pipeline::Trajectory>();
    const auto budget = static_cast<std::uint32_t>(config.search.max_expansions);

    pipeline->begin_cycle();
    EXPECT_EQ(pipeline->search_expansions_left(), budget);
    CycleStatus first;
    (void)pipeline->plan_tracking(world, start, target, *out, first);
    ASSERT_EQ(first.search, search::SearchStatus::kBudgetExhausted);
    EXPECT_EQ(first.expansions, budget);
    EXPECT_EQ(pipeline->search_expansions_left(), 0u);
    EXPECT_FALSE(pipeline->tracking_budget_left());
    CycleStatus second;
    (void)pipeline->plan_tracking(world, start, target, *out, second);
    EXPECT_EQ(second.expansions, 0u) << "nothing left this cycle";

    // The next cycle has the whole budget again.
    pipeline->begin_cycle();
    CycleStatus next;
    (void)pipeline->plan_tracking(world, start, target, *out, next);
    EXPECT_EQ(next.expansions, budget);
    EXPECT_LE(pipeline->backend_evaluations_left(), config.backend.max_call_evaluations);
}

}  // namespace
}  // namespace kestrel::tracker::test
