// Guided plans: a vehicle stuck in a pocket of obstacles far from the person plans along a grid
// path out of it, on a coarse grid of whole free cells so that a corridor can follow; no heap.
#include <gtest/gtest.h>

#include <functional>
#include <vector>

#include "alloc_guard.hpp"
#include "tracker/plan_checks.hpp"
#include "tracker_harness.hpp"

namespace kestrel::tracker::test {
namespace {

// Free everywhere in the arena except inside the boxes (no inflation: the boxes are what the
// vehicle's centre must avoid).
class BoxesMap final : public map::OccupancyQuery {
  public:
    explicit BoxesMap(std::vector<Eigen::AlignedBox3d> boxes) : boxes_(std::move(boxes)) {}
    double resolution() const override { return 0.1; }
    Eigen::AlignedBox3d bounds() const override {
        return Eigen::AlignedBox3d(Eigen::Vector3d(-10, -10, 0), Eigen::Vector3d(10, 10, 3));
    }
    bool is_free(const Eigen::Vector3d& p) const override {
        return is_box_free(Eigen::AlignedBox3d(p, p));
    }
    bool is_box_free(const Eigen::AlignedBox3d& box) const override {
        if (!bounds().contains(box)) return false;
        for (const Eigen::AlignedBox3d& b : boxes_) {
            if (b.intersects(box)) return false;
        }
        return true;
    }

  private:
    std::vector<Eigen::AlignedBox3d> boxes_;
};

TEST(CoarseClearanceMap, AGapOneFineCellWideIsClosedOnTheCoarseGrid) {
    // Two walls leave a gap 0.1 m wide at x in (1.0, 1.1): a fine cell's centre fits, no cell
    // of twice the size does.
    const BoxesMap fine(
        {Eigen::AlignedBox3d(Eigen::Vector3d(0.0, -1, 0), Eigen::Vector3d(1.0, 1, 3)),
         Eigen::AlignedBox3d(Eigen::Vector3d(1.1, -1, 0), Eigen::Vector3d(2.0, 1, 3))});
    const CoarseClearanceMap coarse(fine);
    EXPECT_DOUBLE_EQ(coarse.resolution(), 0.2);
    const Eigen::Vector3d in_gap(1.05, 0.0, 1.5);
    EXPECT_TRUE(fine.is_free(in_gap));
    EXPECT_FALSE(coarse.is_free(in_gap));
    // Away from the walls both agree, and a box is free only when grown by a fine cell it is.
    const Eigen::Vector3d open(3.0, 0.0, 1.5);
    EXPECT_TRUE(coarse.is_free(open));
    EXPECT_TRUE(coarse.is_box_free(
        Eigen::AlignedBox3d(Eigen::Vector3d(2.15, -0.1, 1.0), Eigen::Vector3d(2.5, 0.1, 1.2))));
    EXPECT_FALSE(coarse.is_box_free(
        Eigen::AlignedBox3d(Eigen::Vector3d(2.05, -0.1, 1.0), Eigen::Vector3d(2.5, 0.1, 1.2))));
}

// The vehicle takes off inside a U of walls (closed towards the person, open behind), higher
// than the altitude limit; the person stands 4.5 m ahead, beyond the closed end. The hybrid A*'s
// 1.5 s horizon sees no way round, so plans stop at the wall. Returns the nearest horizontal
// distance to the person over `seconds` and the guided plans committed.
struct PocketRun {
    double nearest = 1e9;
    std::uint64_t guided_plans = 0;
    double nearest_wall = 1e9;
    int cycles = 0;
    int guided_cycles = 0;  // cycles that planned guided (committed or not)
};

PocketRun fly_out_of_a_pocket(const TrackerConfig& config, double seconds) {
    Harness h(config);
    const Eigen::Vector3d person(4.5, 0.0, 1.0);
    h.target = [person](double) { return person; };
    const std::vector<Eigen::AlignedBox3d> walls = {
        Eigen::AlignedBox3d(Eigen::Vector3d(1.0, -1.6, 0.0), Eigen::Vector3d(1.2, 1.6, 3.0)),
        Eigen::AlignedBox3d(Eigen::Vector3d(-2.5, 1.4, 0.0), Eigen::Vector3d(1.2, 1.6, 3.0)),
        Eigen::AlignedBox3d(Eigen::Vector3d(-2.5, -1.6, 0.0), Eigen::Vector3d(1.2, -1.4, 3.0)),
    };
    for (const Eigen::AlignedBox3d& w : walls) h.add_wall(w);
    start_tracking(h);
    PocketRun run;
    std::uint64_t seen_cycles = h.tracker().counters().cycles;
    const std::function<void()> each_tick = [&] {
        if (h.tracker().counters().cycles != seen_cycles) {
            seen_cycles = h.tracker().counters().cycles;
            ++run.cycles;
            run.guided_cycles += h.tracker().status().guided ? 1 : 0;
        }
        const Eigen::Vector3d p = h.vehicle().position;
        run.nearest = std::min(run.nearest, (person - p).head<2>().norm());
        for (const Eigen::AlignedBox3d& w : walls)
            run.nearest_wall = std::min(run.nearest_wall, w.exteriorDistance(p));
    };
    {
        kestrel::test::NoHeapScope guard("stuck, guided and tracking cycles");
        h.run(seconds, each_tick);
    }
    run.guided_plans = h.tracker().counters().guided_plans;
    return run;
}

// 20 s in the pocket with the test configuration changed by `change`.
PocketRun fly_out_of_a_pocket_with(const std::function<void(TrackerConfig&)>& change) {
    TrackerConfig config = test_config();
    change(config);
    return fly_out_of_a_pocket(config, 20.0);
}

TEST(TrackerGuided, AVehicleStuckInAPocketFliesOutAlongTheGridPath) {
    const PocketRun run = fly_out_of_a_pocket(test_config(), 20.0);
    EXPECT_GT(run.guided_plans, 0u);
    EXPECT_LT(run.nearest, 3.0) << "it got round the pocket to the person";
    // The body (0.2 m) never touched a wall.
    EXPECT_GT(run.nearest_wall, 0.2);
}

TEST(TrackerGuided, WithoutGuidanceTheSameVehicleStaysInThePocket) {
    const PocketRun run =
        fly_out_of_a_pocket_with([](TrackerConfig& c) { c.guide_distance_m = 0; });
    EXPECT_EQ(run.guided_plans, 0u);
    EXPECT_GT(run.nearest, 3.0);
}

// A guided plan that fails (here: a grid budget too small to leave the pocket) hands the
// cycles back to the hybrid A*, and being stuck must build up again before the next try.
TEST(TrackerGuided, AFailedGuidedPlanHandsBackToTheHybridSearch) {
    const PocketRun run =
        fly_out_of_a_pocket_with([](TrackerConfig& c) { c.guide_max_expansions = 1; });
    EXPECT_EQ(run.guided_plans, 0u);
    EXPECT_GT(run.guided_cycles, 0) << "it was stuck and tried";
    // At most one try per stuck time (1.5 s at 20 Hz: 1 cycle in 30).
    EXPECT_LT(run.guided_cycles * 10, run.cycles);
}

TEST(TrackerGuided, AGuideDistanceInsideTheStandoffIsRejected) {
    TrackerConfig config = test_config();
    EXPECT_EQ(config.validate(), Status::kOk);
    config.guide_distance_m = 0.5 * config.standoff_distance_m;  // holding it would be "stuck"
    EXPECT_EQ(config.validate(), Status::kInvalidArgument);
    config.guide_distance_m = 0.0;  // never guided
    EXPECT_EQ(config.validate(), Status::kOk);
}

}  // namespace
}  // namespace kestrel::tracker::test
