// Work bounds as tests: every worst-case fixture must stay within its budgets and must really
// be the worst case it claims (the budget it is built to exhaust is exhausted). Exact and
// machine-independent: the counters are work, not time.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <string>

#include "platform_linux/common/params_file.hpp"
#include "wcet_fixture.hpp"

namespace kestrel::wcet {
namespace {

FixtureReport run_fixture(const std::string& name) {
    std::unique_ptr<Fixture> fixture = make_fixture(name);
    EXPECT_NE(fixture, nullptr) << name;
    if (!fixture) return {};
    std::string error;
    EXPECT_TRUE(fixture->setup(error)) << error;
    fixture->run();
    return fixture->report();
}

void expect_within_budgets(const FixtureReport& r) {
    ASSERT_FALSE(r.counters.empty());
    for (const WorkCounter& c : r.counters) {
        EXPECT_GE(c.value, 0) << r.stage << " " << c.name;
        if (c.budget >= 0) {
            EXPECT_LE(c.value, c.budget) << r.stage << " " << c.name;
        }
    }
}

TEST(WcetFixtures, EveryFixtureIsRegisteredAndBuilds) {
    const std::vector<std::string> names = fixture_names();
    EXPECT_GE(names.size(), 5u);
    EXPECT_EQ(make_fixture("no_such_fixture"), nullptr);
    for (const std::string& name : names) {
        const FixtureReport r = run_fixture(name);
        EXPECT_FALSE(r.stage.empty()) << name;
        expect_within_budgets(r);
    }
}

// The fit is at least degraded-or-optimal (never failed), every bound-driven axis iterates,
// and no axis passes the cap. The cap itself is not reachable by this QP (see
// docs/timing_budget.md): assert the fixture stays the hardest we know, not that it hits 60.
TEST(WcetFixtures, PredictQpStaysWithinItsIterationCap) {
    const FixtureReport r = run_fixture("predict");
    expect_within_budgets(r);
    EXPECT_NE(r.status, "failed");
    const WorkCounter worst = r.counter("qp_iterations_max_axis");
    EXPECT_GE(worst.value, 5) << "the adversarial window must activate bounds on every axis";
    EXPECT_LE(worst.value, worst.budget);
    // A full window of the board's size (predict_window observations).
    Params params;
    std::string error;
    ASSERT_TRUE(board_params(params, error)) << error;
    EXPECT_EQ(r.counter("window").value, params.predict_window);
}

TEST(WcetFixtures, MapFullFrameAtMaxRange) {
    const FixtureReport r = run_fixture("map");
    expect_within_budgets(r);
    const WorkCounter readings = r.counter("readings");
    EXPECT_EQ(readings.value, readings.budget) << "every pixel on the skip grid is read";
    EXPECT_EQ(r.counter("readings_hit").value, readings.value) << "every reading is a hit";
    const WorkCounter rays = r.counter("rays_cast");
    EXPECT_LE(rays.value, rays.budget);
    // Merging must save little: at least a third of the readings become their own ray, or the
    // ray budget is what stops them (smaller boards).
    EXPECT_GE(3 * rays.value, std::min(readings.value, 3 * rays.budget));
    const WorkCounter over = r.counter("rays_over_budget");
    if (rays.value < rays.budget) {
        EXPECT_EQ(over.value, 0);
    } else {
        EXPECT_EQ(r.status, "budget_exhausted");
    }
    // Long rays: on average more than half the longest DDA.
    EXPECT_GE(2 * r.counter("ray_steps").value,
              rays.value * r.counter("ray_steps_per_ray_max").value);
    const WorkCounter touched = r.counter("voxels_touched");
    EXPECT_LE(touched.value, touched.budget);
}

TEST(WcetFixtures, SearchDeadEndExhaustsTheExpansionBudget) {
    const FixtureReport r = run_fixture("search_budget");
    expect_within_budgets(r);
    EXPECT_EQ(r.status, "budget_exhausted");
    const WorkCounter expansions = r.counter("expansions");
    EXPECT_EQ(expansions.value, expansions.budget);
    EXPECT_EQ(expansions.budget, r.counter("flight_max_expansions").value);
    const WorkCounter nodes = r.counter("nodes_used");
    EXPECT_LE(nodes.value, nodes.budget);
}

void expect_grid_spends_pool_or_budget(const FixtureReport& r) {
    expect_within_budgets(r);
    const WorkCounter expansions = r.counter("expansions");
    const WorkCounter nodes = r.counter("nodes_used");
    if (r.status == "budget_exhausted") {
        EXPECT_EQ(expansions.value, expansions.budget);
    } else {
        EXPECT_EQ(r.status, "pool_exhausted");
        EXPECT_EQ(nodes.value, nodes.budget);
    }
    EXPECT_GT(r.counter("path_points").value, 1) << "a partial path towards the goal";
}

// No path out of the room: the search runs until its node pool or its expansion budget is
// spent, and either stops it (whichever is smaller on the board). On the map's cells
// (re-location) and on the coarse grid (guided plans).
TEST(WcetFixtures, GridSearchInAClosedRoomSpendsItsPoolOrBudget) {
    for (const char* fixture : {"grid_relocate", "grid_guided"}) {
        SCOPED_TRACE(fixture);
        expect_grid_spends_pool_or_budget(run_fixture(fixture));
    }
}

TEST(WcetFixtures, CorridorFillsItsCubeCapacity) {
    const FixtureReport r = run_fixture("corridor");
    expect_within_budgets(r);
    EXPECT_EQ(r.status, "capacity");
    const WorkCounter cubes = r.counter("cubes");
    EXPECT_EQ(cubes.value, cubes.budget);
    EXPECT_GE(r.counter("box_checks").value, cubes.value) << "every cube grew";
}

TEST(WcetFixtures, BackendFillsThePiecesAndSpendsItsEvaluationBudget) {
    const FixtureReport r = run_fixture("backend");
    expect_within_budgets(r);
    const WorkCounter pieces = r.counter("pieces");
    EXPECT_EQ(pieces.value, pieces.budget) << "splitting fills the piece capacity";
    EXPECT_EQ(r.counter("budget_exhausted").value, 1) << "some L-BFGS run hit its budget";
    const WorkCounter evaluations = r.counter("lbfgs_evaluations");
    const WorkCounter rounds = r.counter("split_rounds");
    EXPECT_TRUE(evaluations.value == evaluations.budget || rounds.value == rounds.budget)
        << "the call's evaluation budget or every splitting round is spent: " << evaluations.value
        << " / " << evaluations.budget << " evaluations, " << rounds.value << " / " << rounds.budget
        << " rounds";
    EXPECT_NE(r.status, "validated") << "the fixture is built so validation keeps failing";
}

TEST(WcetFixtures, SafeStopTriesEveryBrakeAndFindsNone) {
    const FixtureReport r = run_fixture("safe_stop");
    expect_within_budgets(r);
    EXPECT_EQ(r.status, "no_stop") << "the wall must be inside every brake's path";
    const WorkCounter brakes = r.counter("brakes");
    EXPECT_EQ(brakes.value, brakes.budget) << "the end and every earlier point are tried";
    // Six candidate durations per brake, the gentlest at the speed limit over a second long.
    EXPECT_GT(r.counter("samples").value, brakes.value * 600);
}

TEST(WcetFixtures, EmergencyBrakeTriesEveryBrakeAndNoneIsFree) {
    const FixtureReport r = run_fixture("emergency_brake");
    expect_within_budgets(r);
    EXPECT_EQ(r.status, "unverified") << "the walls must be inside every brake's path";
    const WorkCounter pieces = r.counter("path_brake_pieces");
    EXPECT_EQ(pieces.value, pieces.budget) << "the brake along the trajectory was built";
    // Three brakes (straight, after the end, along the path) of six candidates each, the
    // gentlest at the top speed well over a second long.
    EXPECT_GT(r.counter("samples").value, 3 * 600);
}

// One rebuild of the near-unknown layer with every voxel unknown, at the height where the near
// disc makes the most work: most columns spread the kernel, and many need a distance per voxel.
TEST(WcetFixtures, UnknownLayerRebuildAtTheHeightWithTheMostWork) {
    const FixtureReport r = run_fixture("unknown_layer");
    expect_within_budgets(r);
    EXPECT_EQ(r.status, "rebuilt");
    EXPECT_EQ(r.counter("rebuilds").value, 1);
    const WorkCounter spread = r.counter("spread_columns");
    EXPECT_GT(spread.value, spread.budget / 2);
    EXPECT_GT(spread.budget, 5000) << "thousands of columns lie within the top speed's radius";
    EXPECT_GT(r.counter("kernel_columns").value, 20);
    // Columns cut by the sphere test every unknown level: far more tests than columns.
    EXPECT_GT(r.counter("distance_tests").value, 10 * spread.budget);
    // Outside the 3.2 m band (its middle is not the worst height).
    EXPECT_GT(r.counter("height_off_band_middle_cm").value, 160);
}

TEST(WcetFixtures, SchedulerWorstTickHasEveryTaskDue) {
    const FixtureReport r = run_fixture("scheduler");
    expect_within_budgets(r);
    const WorkCounter due = r.counter("tasks_due");
    EXPECT_EQ(due.value, due.budget);
    EXPECT_EQ(r.counter("tasks_run").value + r.counter("slips").value, due.value);
    EXPECT_EQ(r.counter("ticks").value, 1);
}

TEST(WcetFixtures, RepeatRunsGiveIdenticalCounters) {
    for (const std::string& name : fixture_names()) {
        const FixtureReport a = run_fixture(name);
        const FixtureReport b = run_fixture(name);
        ASSERT_EQ(a.counters.size(), b.counters.size()) << name;
        for (std::size_t i = 0; i < a.counters.size(); ++i) {
            EXPECT_EQ(a.counters[i].value, b.counters[i].value)
                << name << " " << a.counters[i].name;
        }
    }
}

// kestrel_wcet --params: the fixtures then read the given file, so the worst case under other
// budgets can be measured; here the back-end's evaluation budget of one call.
TEST(WcetFixtures, AParamsFileSetsTheBudgetsTheFixturesRunUnder) {
    const std::string path = ::testing::TempDir() + "wcet_small_budgets.params";
    {
        std::ifstream in(platform::board_params_path());
        std::ofstream out(path);
        out << in.rdbuf() << "\nbackend_max_call_evaluations 100\n";
    }
    const WorkCounter board_budget = run_fixture("backend").counter("lbfgs_evaluations");
    use_params_file(path);
    const FixtureReport small = run_fixture("backend");
    use_params_file("");
    expect_within_budgets(small);
    EXPECT_EQ(small.counter("lbfgs_evaluations").budget, 100);
    EXPECT_EQ(small.counter("lbfgs_evaluations").value, 100) << "the fixture spends it all";
    EXPECT_NE(board_budget.budget, 100);
    EXPECT_EQ(run_fixture("backend").counter("lbfgs_evaluations").budget, board_budget.budget);
}

}  // namespace
}  // namespace kestrel::wcet
