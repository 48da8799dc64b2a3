// The tracking plan's back-end also starts from the front end's own path and timing
// (backend_path_guess): a vehicle at rest beside a person who starts to run is sent after them
// at once, instead of on the slow detour the geometric guesses lead the optimizer to.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>

#include "../search/search_test_support.hpp"
#include "tracker/planning_pipeline.hpp"
#include "tracker_harness.hpp"

namespace kestrel::tracker::test {
namespace {

using Pipeline = PlanningPipeline<SmallCapacities>;

// The stand-off point of a person running off along +x: from v0, at 3 m/s^2, up to 3.9 m/s.
class StartingRunner final : public search::TargetFuture {
  public:
    StartingRunner(const Eigen::Vector3d& standoff, double v0) : standoff_(standoff), v0_(v0) {}
    Eigen::Vector3d position_at(double tau) const override {
        const double ramp = std::min(tau, (kTopSpeed - v0_) / kAccel);
        const double x = v0_ * ramp + 0.5 * kAccel * ramp * ramp + kTopSpeed * (tau - ramp);
        return standoff_ + Eigen::Vector3d(x, 0.0, 0.0);
    }
    Eigen::Vector3d velocity_at(double tau) const override {
        return Eigen::Vector3d(std::min(kTopSpeed, v0_ + kAccel * tau), 0.0, 0.0);
    }

  private:
    static constexpr double kAccel = 3.0;
    static constexpr double kTopSpeed = 3.9;
    Eigen::Vector3d standoff_;
    double v0_;
};

struct Plan {
    double search_duration = 0.0;
    double duration = 0.0;
    double speed_along_at_half_second = 0.0;
    double slowest_along = 0.0;  // the least velocity along the run over the whole plan
};

Plan plan_after_runner(bool path_guess, double runner_speed) {
    TrackerConfig config = test_config();
    config.backend.path_guess = path_guess;
    // The boards' frame for the heuristic: in the paper's frozen one (0) the front end itself
    // runs away from the person first, and its timing is then no better a start.
    config.search.goal_motion = 0.3;
    auto pipeline = std::make_unique<Pipeline>();
    EXPECT_EQ(pipeline->configure(config), Status::kOk);
    const sim::World world = kestrel::test::empty_world();
    const StartingRunner runner(Eigen::Vector3d(0.0, -0.8, 1.4), runner_speed);
    traj::KinematicState start;
    start.p = Eigen::Vector3d(0.0, 0.0, 1.4);
    auto out = std::make_unique<Pipeline::Trajectory>();
    pipeline->begin_cycle();
    CycleStatus status;
    EXPECT_EQ(pipeline->plan_tracking(world, start, runner, *out, status), PlanOutcome::kCommitted);
    Plan plan;
    plan.search_duration = pipeline->last_search().path.duration();
    plan.duration = out->duration();
    plan.speed_along_at_half_second = out->state(0.5).v.x();
    plan.slowest_along = out->state(0.5).v.x();
    for (double t = 0.5; t <= plan.duration; t += 0.01) {
        plan.slowest_along = std::min(plan.slowest_along, out->state(t).v.x());
    }
    return plan;
}

TEST(PlanningPipeline, TheBackEndKeepsTheFrontEndsTimingWhenAPersonStartsToRun) {
    for (const double runner_speed : {1.7, 2.5}) {
        SCOPED_TRACE(runner_speed);
        const Plan with = plan_after_runner(true, runner_speed);
        ASSERT_GT(with.search_duration, 0.5);
        EXPECT_LT(with.duration, 1.25 * with.search_duration);
        EXPECT_GT(with.speed_along_at_half_second, 1.0) << "after the runner at once";
        EXPECT_GT(with.slowest_along, 1.0) << "and never turning back";
        // Without it, from the taut string or the Hermite curve, the optimizer's budget ends
        // on a trajectory more than twice as long that turns back on the way.
        const Plan without = plan_after_runner(false, runner_speed);
        EXPECT_GT(without.duration, 2.0 * with.duration);
        EXPECT_LT(without.slowest_along, 0.0);
    }
}

}  // namespace
}  // namespace kestrel::tracker::test
