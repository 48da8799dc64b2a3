// What makes the tracker safe to fly: continuity at every stitch, the per-cycle collision check
// of the committed trajectory, earlier stops, escapes from an obstacle's margin, the geofence, the
// minimum distance to the person, rejected detections, the scheduler's rates, and no heap in the
// steady state.
#include <gtest/gtest.h>

#include "alloc_guard.hpp"
#include "tracker_harness.hpp"

namespace kestrel::tracker::test {
namespace {

// Consecutive setpoints of a continuous trajectory within v_max / a_max differ by at most what
// those limits allow in one setpoint period; a jump in p, v or a at a stitch would not.
void expect_continuous_setpoints(Harness& h, double seconds) {
    const double v_max = h.tracker().config().backend.max_speed;
    const double a_max = h.tracker().config().backend.max_accel;
    const double brake = h.tracker().config().brake_accel;
    hal::Setpoint last = h.link().setpoints().back();
    std::uint64_t seen = h.link().setpoints_sent();
    int checked = 0;
    double worst_dp = 0.0, worst_dv = 0.0;
    h.run(seconds, [&] {
        if (h.link().setpoints_sent() == seen) return;
        seen = h.link().setpoints_sent();
        const hal::Setpoint& s = h.link().setpoints().back();
        const double dt = (s.stamp - last.stamp).seconds();
        worst_dp = std::max(worst_dp, (s.position - last.position).norm() / dt);
        worst_dv = std::max(worst_dv, (s.velocity - last.velocity).norm() / dt);
        EXPECT_LE((s.position - last.position).norm(), (v_max + 1e-6) * dt);
        // Braking quintics may reach a_max; jerk bounds how fast a changes (no step of a).
        EXPECT_LE((s.velocity - last.velocity).norm(), (std::max(a_max, brake) + 1e-6) * dt);
        // Jerk is finite (quintics; the exact stitch is checked in CommittedTrajectory below).
        EXPECT_LE((s.acceleration - last.acceleration).norm(), 300.0 * dt);
        last = s;
        ++checked;
    });
    EXPECT_GT(checked, static_cast<int>(seconds * 40));
}

TEST(TrackerSafety, StitchesAreContinuousWhileTrackingAndSwitchingStates) {
    Harness h;
    h.target = [](double t) {
        // A walk with a turn and a stop: plans change shape and states change.
        const double s = std::max(0.0, t - 5.0);
        if (s < 4.0) return Eigen::Vector3d(2.0 + 1.2 * s, 0.0, 1.0);
        if (s < 8.0) return Eigen::Vector3d(6.8, 1.2 * (s - 4.0), 1.0);
        return Eigen::Vector3d(6.8, 4.8, 1.0);
    };
    start_tracking(h);
    expect_continuous_setpoints(h, 8.0);
    h.detections_on = false;  // relocate, then hold
    expect_continuous_setpoints(h, 6.0);
    EXPECT_EQ(h.tracker().state(), TrackerState::kHold);
    h.detections_on = true;
    expect_continuous_setpoints(h, 2.0);
    // Over 21.5 s of cycles at the board's plan rate (150 at 20 Hz).
    EXPECT_GT(h.tracker().counters().plans_committed, 15u * TaskRates().plan_hz / 2u);
}

TEST(CommittedTrajectory, NewPlanStartsFromTheFlownStateAtTheStitch) {
    Harness h;
    start_tracking(h);
    const auto& committed = h.tracker().committed();
    for (int i = 0; i < 40; ++i) {
        const Timestamp now = Timestamp::from_seconds(h.time());
        const Timestamp stitch = now + Duration::from_seconds(0.05);
        const traj::KinematicState before = committed.state_at(stitch);
        h.run(0.005);  // the plan task runs in this tick or a later one
        if (h.tracker().status().outcome != PlanOutcome::kCommitted) continue;
        if (!(h.tracker().status().stamp == now + Duration::from_ms(5))) continue;
        const Timestamp planned_stitch = h.tracker().status().stamp + Duration::from_seconds(0.05);
        (void)before;
        const traj::KinematicState after = committed.state_at(planned_stitch);
        const traj::KinematicState just_before =
            committed.state_at(planned_stitch - Duration::from_us(1));
        EXPECT_LT((after.p - just_before.p).norm(), 1e-4);
        EXPECT_LT((after.v - just_before.v).norm(), 1e-3);
        EXPECT_LT((after.a - just_before.a).norm(), 1e-2);
    }
}

TEST(TrackerSafety, ObstacleOnTheCommittedPathIsCaughtWithinOneCycle) {
    Harness h;
    start_tracking(h);
    // A wall appears across the committed trajectory, farther ahead than the vehicle needs to
    // stop but nearer than its plans reach.
    const auto& committed = h.tracker().committed();
    const double speed = h.vehicle().velocity.norm();
    const double a_max = h.tracker().config().backend.max_accel;
    // The hardest smooth brake covers 0.75 v^2 / a_max from zero acceleration; the wall's
    // inflated face must lie beyond that, plus one plan period of travel and its half width.
    const double needed = 0.75 * speed * speed / a_max + h.tracker().config().map.inflation_radius +
                          0.05 * speed + 0.4;
    // On the committed trajectory, or beyond its end where the vehicle would brake.
    const traj::KinematicState end = committed.planned_end_state();
    Eigen::Vector3d ahead = end.p;
    committed.sample(Timestamp::from_seconds(h.time()), 0.01, 1000,
                     [&](Timestamp, const traj::KinematicState& s) {
                         ahead = s.p;
                         return (s.p - h.vehicle().position).norm() < needed + 0.1;
                     });
    if ((ahead - h.vehicle().position).norm() < needed) {
        ASSERT_GT(end.v.norm(), 0.5);
        // Inside the brake that follows the end, which the check covers as well.
        const double brake_length = 0.75 * end.v.squaredNorm() / h.tracker().config().brake_accel;
        const double beyond = needed + 0.1 - (end.p - h.vehicle().position).norm();
        ahead = end.p + end.v.normalized() * std::min(beyond, 0.5 * brake_length + 0.3);
    }
    h.add_wall(Eigen::AlignedBox3d(ahead - Eigen::Vector3d(0.1, 1.5, 1.0),
                                   ahead + Eigen::Vector3d(0.1, 1.5, 1.0)));
    const std::uint64_t violations = h.tracker().counters().safety_violations;
    h.run(0.055);  // one plan period and a tick
    EXPECT_GT(h.tracker().counters().safety_violations, violations);
    // Within that cycle the committed trajectory was replaced by one that is free.
    const FencedMap fenced(h.tracker().occupancy(), h.tracker().config().fence);
    const CollisionCheck check =
        check_committed(committed, fenced, Timestamp::from_seconds(h.time()), 0.01, 1000);
    EXPECT_FALSE(check.collides);
    EXPECT_TRUE(h.tracker().state() == TrackerState::kEmergency ||
                h.tracker().state() == TrackerState::kTracking)
        << to_string(h.tracker().state());
    // Keeps flying without hitting it.
    h.run(3.0, [&] { EXPECT_TRUE(h.tracker().occupancy().is_free(h.vehicle().position)); });
}

// A short wall appears beside the vehicle, nearer than the obstacle margin: no planner starts
// from inside a margin, so the tracker first moves out of it (an escape), never towards the wall,
// and then tracks on past it.
TEST(TrackerSafety, StartInsideAnObstaclesMarginEscapesAndTracksOn) {
    Harness h;
    start_tracking(h);
    const double margin = h.tracker().config().map.inflation_radius;
    const Eigen::Vector3d p = h.vehicle().position;
    const double gap = 0.8 * margin;  // from the vehicle's centre to the wall
    // The target walks along +x; the wall is to the vehicle's left and ends just ahead of it.
    const Eigen::AlignedBox3d wall(Eigen::Vector3d(p.x() - 1.0, p.y() + gap, p.z() - 1.0),
                                   Eigen::Vector3d(p.x() + 0.3, p.y() + gap + 0.2, p.z() + 1.0));
    ASSERT_TRUE(h.tracker().occupancy().is_free(p));
    h.add_wall(wall);
    ASSERT_FALSE(h.tracker().occupancy().is_free(p));  // the vehicle is inside the margin now
    const std::uint64_t escapes = h.tracker().counters().escapes;
    double closest = 1e9;
    h.run(3.0, [&] { closest = std::min(closest, wall.exteriorDistance(h.vehicle().position)); });
    EXPECT_GT(h.tracker().counters().escapes, escapes);
    EXPECT_GT(closest, gap - 0.05);  // never nearer the wall than where it started
    EXPECT_TRUE(h.tracker().occupancy().is_free(h.vehicle().position));  // out of the margin
    EXPECT_GT(h.vehicle().position.x(), wall.max().x() + margin);        // and past the wall
    EXPECT_EQ(h.tracker().state(), TrackerState::kTracking);
}

// A person runs at a wall and turns along it just short of it. Plans end at the stand-off point
// at the person's velocity, so for a while a stop from their end would run into the wall: with
// no earlier stop tried those plans are refused and the vehicle flies on what it had; with
// earlier stops tried they are flown up to a point that still stops clear.
struct WallRun {
    std::uint64_t plans_failed = 0;
    std::uint64_t earlier_stops = 0;
    double nearest_wall = 1e9;
    bool stayed_free = true;
};

WallRun run_at_wall(int safe_stop_points) {
    TrackerConfig config = test_config();
    config.safe_stop_points = safe_stop_points;
    Harness h(config);
    h.target = [](double t) {
        const double s = std::max(0.0, t - 5.0);
        const double run = 6.0 / 3.5;  // 3.5 m/s from x = 2 to x = 8, then along the wall
        if (s < run) return Eigen::Vector3d(2.0 + 3.5 * s, 0.0, 1.0);
        return Eigen::Vector3d(8.0, 3.5 * (s - run), 1.0);
    };
    const Eigen::AlignedBox3d wall(Eigen::Vector3d(8.8, -6.0, 0.0),
                                   Eigen::Vector3d(9.0, 12.0, 3.0));
    h.add_wall(wall);
    start_tracking(h);
    WallRun out;
    const std::uint64_t failed_before = h.tracker().counters().plans_failed;
    const std::function<void()> watch = [&] {
        out.nearest_wall = std::min(out.nearest_wall, wall.exteriorDistance(h.vehicle().position));
        out.stayed_free = out.stayed_free && h.tracker().occupancy().is_free(h.vehicle().position);
    };
    {
        // Cutting a plan short and appending its stop is part of the steady-state loop.
        kestrel::test::NoHeapScope guard("the run at the wall");
        h.run(5.0, watch);
    }
    out.earlier_stops = h.tracker().counters().earlier_stops;
    out.plans_failed = h.tracker().counters().plans_failed - failed_before;
    return out;
}

TEST(TrackerSafety, APlanWhoseEndCannotStopIsFlownToAnEarlierSafeStop) {
    const WallRun end_only = run_at_wall(0);
    const WallRun earlier = run_at_wall(4);
    // Measured (host / aarch64 / armhf, whose rounding flies the chase differently): with the
    // end only 58 / 32 / 31 plans refused; with earlier stops 0 / 0 / 10, and 23 / 15 / 22 flown
    // to an earlier stop.
    EXPECT_GE(end_only.plans_failed, 10u);
    EXPECT_EQ(end_only.earlier_stops, 0u);
    EXPECT_GT(earlier.earlier_stops, 0u);
    EXPECT_LT(2 * earlier.plans_failed, end_only.plans_failed)
        << earlier.plans_failed << " refused with earlier stops";
    for (const WallRun& run : {end_only, earlier}) {
        EXPECT_TRUE(run.stayed_free);
        // The inflated margin (0.35 m) on 0.1 m voxels keeps the centre at least 0.35 m less
        // half a voxel diagonal from the wall; the body (0.2 m) never touches it.
        EXPECT_GT(run.nearest_wall, 0.25);
    }
}

TEST(TrackerSafety, NeverLeavesTheGeofence) {
    TrackerConfig config = test_config();
    config.fence = Eigen::AlignedBox3d(Eigen::Vector3d(-5, -5, 0.5), Eigen::Vector3d(4, 5, 2.2));
    Harness h(config);
    h.target = [](double t) {
        return Eigen::Vector3d(1.0 + 0.8 * std::max(0.0, t - 5.0), 0.0, 1.0);
    };
    start_tracking(h);
    h.run(10.0, [&] {
        EXPECT_TRUE(config.fence.contains(h.vehicle().position))
            << h.vehicle().position.transpose();
    });
    EXPECT_GT(h.vehicle().position.x(), 2.5);  // it did follow up to the fence
}

TEST(TrackerSafety, KeepsTheMinimumDistanceToThePerson) {
    Harness h;
    // The person walks towards the vehicle and past it.
    h.target = [](double t) {
        return Eigen::Vector3d(3.0 - 0.8 * std::max(0.0, t - 5.0), 0.3, 1.0);
    };
    start_tracking(h);
    double nearest = 1e9;
    h.run(8.0, [&] {
        nearest = std::min(nearest, (h.target(h.time()) - h.vehicle().position).head<2>().norm());
    });
    // Plans keep 0.8 m from the *predicted* person; a person walking straight at the vehicle is
    // predicted late, so the actual closest approach is smaller (0.48 m when measured). It must
    // stay above contact: the vehicle's radius (0.2 m) plus a person's (0.25 m).
    EXPECT_GE(nearest, 0.45);
}

TEST(TrackerSafety, LateFutureAndBrokenDetectionsAreRejectedAndCounted) {
    Harness h;
    start_tracking(h);
    auto& tracker = h.tracker();
    const Timestamp now = Timestamp::from_seconds(h.time());
    hal::TargetDetection d;
    d.position = Eigen::Vector3d(1, 0, 0);
    d.stamp = now - Duration::from_seconds(2.0);
    EXPECT_FALSE(tracker.on_detection(d, Eigen::Isometry3d::Identity()));
    d.stamp = now + Duration::from_seconds(1.0);
    EXPECT_FALSE(tracker.on_detection(d, Eigen::Isometry3d::Identity()));
    d.stamp = now;
    d.position.x() = std::nan("");
    EXPECT_FALSE(tracker.on_detection(d, Eigen::Isometry3d::Identity()));
    EXPECT_EQ(tracker.rejects().get(TrackerReject::kDetectionLate), 1u);
    EXPECT_EQ(tracker.rejects().get(TrackerReject::kDetectionFuture), 1u);
    EXPECT_EQ(tracker.rejects().get(TrackerReject::kDetectionNotFinite), 1u);
    hal::VehicleState broken = h.vehicle();
    broken.position.x() = std::numeric_limits<double>::infinity();
    tracker.on_vehicle_state(broken);
    EXPECT_EQ(tracker.rejects().get(TrackerReject::kStateNotFinite), 1u);
    h.run(1.0);
    EXPECT_EQ(tracker.state(), TrackerState::kTracking);
}

TEST(FlightStack, RunsEveryTaskAtItsRate) {
    Harness h;
    h.run(10.0);
    const auto& scheduler = h.stack().scheduler();
    ASSERT_EQ(scheduler.task_count(), kFlightTasks);
    for (std::size_t i = 0; i < scheduler.task_count(); ++i) {
        const double expected = 10.0 * scheduler.spec(i).rate_hz;
        EXPECT_NEAR(static_cast<double>(scheduler.stats(i).runs), expected, 1.0)
            << scheduler.spec(i).name;
        // Plan and sense budgets do not fit one tick together: when both are due, sense waits
        // one tick (a slip), but no period is ever lost.
        EXPECT_EQ(scheduler.stats(i).skipped_periods, 0u) << scheduler.spec(i).name;
    }
}

TEST(TrackerSafety, NoHeapOverAThousandPlanningCycles) {
    Harness h;
    start_tracking(h);
    h.target = [](double t) {
        return Eigen::Vector3d(2.0 + 1.5 * std::cos(0.2 * t) * t * 0.1, 2.0 * std::sin(0.3 * t),
                               1.0);
    };
    const std::uint64_t cycles = h.tracker().counters().cycles;
    {
        kestrel::test::NoHeapScope guard("1000 planning cycles");
        h.run(1000.0 / board::kPlanHz + 0.1);  // the board's plan rate: 1000 cycles
    }
    EXPECT_GE(h.tracker().counters().cycles - cycles, 1000u);
    EXPECT_GT(h.tracker().counters().plans_committed, 500u);
}

}  // namespace
}  // namespace kestrel::tracker::test
