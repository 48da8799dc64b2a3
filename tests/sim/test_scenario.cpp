#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "platform_linux/sim/scenario.hpp"

namespace kestrel::sim {
namespace {

using nlohmann::json;
// A readable failure that shows the whole message.
::testing::AssertionResult contains(const std::string& text, const std::string& part) {
    if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure()
           << "\n  \"" << text << "\"\ndoes not contain\n  \"" << part << "\"";
}
#define EXPECT_CONTAINS(text, part) EXPECT_TRUE(contains((text), (part)))

json full() {
    return json::parse(R"({
      "name": "full", "seed": 9, "duration_s": 30,
      "world": { "bounds_min": [-8, -6, 0], "bounds_max": [8, 6, 3.5],
                 "obstacles": [ {"type": "cylinder", "center": [3, 2], "radius": 0.4, "z_min": 0, "z_max": 2.5},
                                {"type": "box", "min": [-4, -3, 0], "max": [-3, -1, 2]} ],
                 "random_forest": {"count": 30, "radius": [0.2, 0.4], "height": [1.0, 2.0], "min_gap": 1.0} },
      "target": { "waypoints": [[0, 0, 0, 1.2], [4, 4, 0, 1.2], [8, 4, 3, 1.2]] },
      "uav": { "start": [-1.5, 0, 1.5], "v_max": 3.5, "a_max": 4.0, "radius": 0.25 },
      "sensing": { "detection_noise_m": 0.1, "dropout": 0.2, "ground_truth_prediction": true } })");
}

json minimal() {
    return json::parse(R"({ "name": "min", "duration_s": 10,
      "world": { "bounds_min": [-5, -5, 0], "bounds_max": [5, 5, 3] },
      "target": { "random": {} }, "uav": { "start": [0, 0, 1] } })");
}

ScenarioLoad parse(const json& j) { return parse_scenario(j.dump(), "s.json"); }

std::string error_of(const json& j) {
    const ScenarioLoad load = parse(j);
    EXPECT_FALSE(load.ok());
    return load.error;
}

TEST(Scenario, FullFileParsesEveryField) {
    const ScenarioLoad load = parse(full());
    ASSERT_TRUE(load.ok()) << load.error;
    EXPECT_TRUE(load.warnings.empty());
    const Scenario& s = *load.scenario;
    EXPECT_EQ(s.name, "full");
    EXPECT_EQ(s.seed, 9u);
    EXPECT_DOUBLE_EQ(s.duration_s, 30.0);
    EXPECT_EQ(s.world.bounds_min, Eigen::Vector3d(-8, -6, 0));
    EXPECT_EQ(s.world.bounds_max, Eigen::Vector3d(8, 6, 3.5));
    ASSERT_EQ(s.world.obstacles.size(), 2u);
    EXPECT_EQ(s.world.obstacles[0].shape, ObstacleShape::kCylinder);
    EXPECT_EQ(s.world.obstacles[0].center, Eigen::Vector2d(3, 2));
    EXPECT_DOUBLE_EQ(s.world.obstacles[0].radius, 0.4);
    EXPECT_DOUBLE_EQ(s.world.obstacles[0].z_max, 2.5);
    EXPECT_EQ(s.world.obstacles[1].shape, ObstacleShape::kBox);
    EXPECT_EQ(s.world.obstacles[1].center, Eigen::Vector2d(-3.5, -2));
    EXPECT_EQ(s.world.obstacles[1].half_size, Eigen::Vector2d(0.5, 1.0));
    EXPECT_DOUBLE_EQ(s.world.obstacles[1].z_max, 2.0);
    ASSERT_TRUE(s.world.random_forest.has_value());
    EXPECT_EQ(s.world.random_forest->count, 30);
    EXPECT_DOUBLE_EQ(s.world.random_forest->radius_max, 0.4);
    EXPECT_DOUBLE_EQ(s.world.random_forest->height_min, 1.0);
    EXPECT_DOUBLE_EQ(s.world.random_forest->min_gap, 1.0);
    ASSERT_EQ(s.target.kind, TargetSpec::Kind::kWaypoints);
    ASSERT_EQ(s.target.waypoints.size(), 3u);
    EXPECT_DOUBLE_EQ(s.target.waypoints[2].t, 8.0);
    EXPECT_EQ(s.target.waypoints[2].position, Eigen::Vector3d(4, 3, 1.2));
    EXPECT_EQ(s.uav.start, Eigen::Vector3d(-1.5, 0, 1.5));
    EXPECT_DOUBLE_EQ(s.uav.v_max, 3.5);
    EXPECT_DOUBLE_EQ(s.uav.a_max, 4.0);
    EXPECT_DOUBLE_EQ(s.uav.radius, 0.25);
    EXPECT_DOUBLE_EQ(s.sensing.detection_noise_m, 0.1);
    EXPECT_DOUBLE_EQ(s.sensing.dropout, 0.2);
    EXPECT_TRUE(s.sensing.ground_truth_prediction);
}

TEST(Scenario, OptionalFieldsTakeTheirDefaults) {
    const ScenarioLoad load = parse(minimal());
    ASSERT_TRUE(load.ok()) << load.error;
    const Scenario& s = *load.scenario;
    EXPECT_EQ(s.seed, 0u);
    EXPECT_TRUE(s.world.obstacles.empty());
    EXPECT_FALSE(s.world.random_forest.has_value()) << "a forest only when asked for";
    EXPECT_EQ(s.target.kind, TargetSpec::Kind::kRandom);
    EXPECT_DOUBLE_EQ(s.target.random.mean_speed, 1.5);
    EXPECT_DOUBLE_EQ(s.target.random.max_speed, 2.9);
    EXPECT_DOUBLE_EQ(s.target.random.max_acc, 3.0);
    EXPECT_DOUBLE_EQ(s.target.random.height, 1.2);
    EXPECT_DOUBLE_EQ(s.uav.v_max, 4.0);
    EXPECT_DOUBLE_EQ(s.uav.a_max, 5.0);
    EXPECT_DOUBLE_EQ(s.uav.radius, 0.2);
    EXPECT_DOUBLE_EQ(s.sensing.detection_noise_m, 0.05);
    EXPECT_DOUBLE_EQ(s.sensing.dropout, 0.0);
    EXPECT_FALSE(s.sensing.ground_truth_prediction);
    // A forest with no fields is the paper's.
    json j = minimal();
    j["world"]["random_forest"] = json::object();
    const ScenarioLoad forest = parse(j);
    ASSERT_TRUE(forest.ok()) << forest.error;
    EXPECT_EQ(forest.scenario->world.random_forest->count, 140);
}

TEST(Scenario, EveryRequiredFieldMissingIsNamed) {
    const char* required[][2] = {{"", "name"},
                                 {"", "duration_s"},
                                 {"", "world"},
                                 {"world", "bounds_min"},
                                 {"world", "bounds_max"},
                                 {"", "target"},
                                 {"", "uav"},
                                 {"uav", "start"}};
    for (const auto& r : required) {
        json j = minimal();
        json& parent = std::string(r[0]).empty() ? j : j[r[0]];
        parent.erase(r[1]);
        const std::string field = std::string(r[0]).empty() ? r[1] : std::string(r[0]) + "." + r[1];
        EXPECT_CONTAINS(error_of(j), ("s.json: field `" + field + "`: missing (required: "))
            << field;
    }
    json j = full();
    j["world"]["obstacles"][0].erase("radius");
    EXPECT_EQ(error_of(j),
              "s.json: field `world.obstacles[0].radius`: missing (required: a number > 0)");
    j = full();
    j["world"]["obstacles"][1].erase("max");
    EXPECT_CONTAINS(error_of(j), ("field `world.obstacles[1].max`: missing"));
}

TEST(Scenario, WrongTypesAndValuesSayWhatWasExpected) {
    struct Case {
        const char* pointer;
        json value;
        const char* message;
    };
    const Case cases[] = {
        {"/name", 3, "field `name`: expected a non-empty string, got number"},
        {"/name", "", "field `name`: expected a non-empty string"},
        {"/seed", -1, "field `seed`: expected an integer >= 0"},
        {"/seed", 1.5, "field `seed`: expected an integer >= 0"},
        {"/duration_s", "40", "field `duration_s`: expected a number, got string"},
        {"/duration_s", 0, "field `duration_s`: expected a number > 0"},
        {"/world", json::array(), "field `world`: expected an object, got array"},
        {"/world/bounds_min", json::array({1, 2}),
         "field `world.bounds_min`: expected an array of 3 numbers"},
        {"/world/bounds_min", json::array({1, "a", 2}),
         "field `world.bounds_min`: expected an array of 3 numbers"},
        {"/world/bounds_max", json::array({5, 5, 0}),
         "field `world.bounds_max`: expected every coordinate above `world.bounds_min`"},
        {"/world/obstacles", json::object(),
         "field `world.obstacles`: expected an array, got object"},
        {"/world/obstacles/0/type", "sphere",
         "field `world.obstacles[0].type`: expected \"cylinder\" or \"box\""},
        {"/world/obstacles/0/center", json::array({1, 2, 3}),
         "field `world.obstacles[0].center`: expected an array of 2 numbers"},
        {"/world/obstacles/0/radius", -0.1,
         "field `world.obstacles[0].radius`: expected a number > 0"},
        {"/world/obstacles/0/z_max", -1,
         "field `world.obstacles[0].z_max`: expected a number > z_min"},
        {"/world/obstacles/1/max", json::array({-3, -1, 0}),
         "field `world.obstacles[1].max`: expected every coordinate above the box's `min`"},
        {"/world/random_forest/count", 2.5,
         "field `world.random_forest.count`: expected an integer in [0, 100000]"},
        {"/world/random_forest/radius", json::array({0.5, 0.2}),
         "field `world.random_forest.radius`: expected an array of 2 numbers [lo, hi] with 0 < lo "
         "<= hi"},
        {"/world/random_forest/min_gap", -1,
         "field `world.random_forest.min_gap`: expected a number >= 0"},
        {"/target/waypoints", json::array(),
         "field `target.waypoints`: expected a non-empty array"},
        {"/target/waypoints/1", json::array({4, 4, 0}),
         "field `target.waypoints[1]`: expected an array of 4 numbers [t, x, y, z]"},
        {"/uav/start", "here", "field `uav.start`: expected an array of 3 numbers"},
        {"/uav/v_max", 0, "field `uav.v_max`: expected a number > 0"},
        {"/sensing/dropout", 1.5, "field `sensing.dropout`: expected a number in [0, 1]"},
        {"/sensing/detection_noise_m", -0.1,
         "field `sensing.detection_noise_m`: expected a number >= 0"},
        {"/sensing/ground_truth_prediction", 1,
         "field `sensing.ground_truth_prediction`: expected true or false, got number"},
    };
    for (const Case& c : cases) {
        json j = full();
        j[json::json_pointer(c.pointer)] = c.value;
        EXPECT_CONTAINS(error_of(j), (std::string("s.json: ") + c.message)) << c.pointer;
    }
    json j = minimal();
    j["target"]["random"]["max_speed"] = 1.0;
    EXPECT_CONTAINS(error_of(j),
                    ("field `target.random.max_speed`: expected a number >= mean_speed"));
}

TEST(Scenario, UnknownFieldsAreErrors) {
    const char* pointers[] = {"/colour",
                              "/world/size",
                              "/world/obstacles/0/height",
                              "/world/obstacles/1/radius",
                              "/world/random_forest/density",
                              "/target/speed",
                              "/uav/mass",
                              "/sensing/fov"};
    for (const char* p : pointers) {
        json j = full();
        j[json::json_pointer(p)] = 1;
        std::string field = std::string(p + 1);
        for (char& ch : field) ch = ch == '/' ? '.' : ch;
        // Array indices are written [i].
        for (const char* idx : {".0", ".1"}) {
            const auto at = field.find(idx);
            if (at != std::string::npos) field.replace(at, 2, std::string("[") + idx[1] + "]");
        }
        EXPECT_CONTAINS(error_of(j), ("s.json: field `" + field + "`: unknown field (known here: "))
            << p;
    }
    json j = minimal();
    j["target"]["random"]["speed"] = 1;
    EXPECT_CONTAINS(error_of(j), ("field `target.random.speed`: unknown field (known here: "
                                  "mean_speed, max_speed, max_acc, height)"));
    j = minimal();
    j["faults"] = json::object();
    EXPECT_CONTAINS(error_of(j),
                    ("field `faults`: expected an array of fault objects, got object"));
}

TEST(Scenario, WaypointTimesMustStrictlyIncrease) {
    json j = full();
    j["target"]["waypoints"][2][0] = 4;
    EXPECT_EQ(error_of(j),
              "s.json: field `target.waypoints[2]`: time 4 is not after the previous "
              "waypoint's 4 (times must strictly increase)");
}

TEST(Scenario, ExactlyOneTargetKind) {
    json both = full();
    both["target"]["random"] = json::object();
    EXPECT_EQ(error_of(both),
              "s.json: field `target`: expected exactly one of `waypoints` or `random`");
    json neither = full();
    neither["target"] = json::object();
    EXPECT_EQ(error_of(neither),
              "s.json: field `target`: expected exactly one of `waypoints` or `random`");
}

TEST(Scenario, StartInsideAnObstacleOrOutsideTheBoundsIsAnError) {
    json j = full();
    j["uav"]["start"] = json::array({3.0, 2.5, 1.0});
    EXPECT_CONTAINS(error_of(j), ("s.json: field `uav.start`: [3, 2.5, 1] is inside obstacle "
                                  "`world.obstacles[0]`"));
    j["uav"]["start"] = json::array({3.0, 2.5, 2.8});  // above the cylinder (and its radius)
    EXPECT_TRUE(parse(j).ok());
    j["uav"]["start"] = json::array({-3.5, -2.0, 0.5});
    EXPECT_CONTAINS(error_of(j), ("is inside obstacle `world.obstacles[1]`"));
    j["uav"]["start"] = json::array({0, 0, 5});
    EXPECT_CONTAINS(error_of(j), ("field `uav.start`: [0, 0, 5] is outside the world's bounds"));
}

TEST(Scenario, FastTargetsWarnAndImpossibleOnesAreErrors) {
    json j = full();
    j["target"]["waypoints"] = json::parse("[[0, -6, 0, 1], [2, -1, 0, 1], [4, 4, 0, 1]]");
    j["uav"]["v_max"] = 3.0;  // the path peaks at 3.33 m/s (t = 4/3 s)
    const ScenarioLoad fast = parse(j);
    ASSERT_TRUE(fast.ok()) << fast.error;
    ASSERT_EQ(fast.warnings.size(), 1u);
    EXPECT_CONTAINS(fast.warnings[0], ("s.json: field `target.waypoints`: the target's path "
                                       "reaches 3.33 m/s near t = 1.35 s, above uav.v_max 3 m/s"));
    j["uav"]["v_max"] = 1.0;
    EXPECT_CONTAINS(error_of(j), ("field `target.waypoints`: the target's path reaches 3.33 "
                                  "m/s near t = 1.35 s, beyond any vehicle (over 3 x uav.v_max"));
    json r = minimal();
    r["target"]["random"]["max_speed"] = 4.5;
    const ScenarioLoad random = parse(r);
    ASSERT_TRUE(random.ok()) << random.error;
    ASSERT_EQ(random.warnings.size(), 1u);
    EXPECT_CONTAINS(random.warnings[0], ("field `target.random.max_speed`: target speeds up to "
                                         "4.5 m/s exceed uav.v_max 4 m/s"));
    r["target"]["random"]["max_speed"] = 12.5;
    EXPECT_CONTAINS(error_of(r), ("beyond any vehicle"));
}

TEST(Scenario, TargetThroughAnObstacleOrOutsideTheBoundsWarns) {
    json j = full();
    j["target"]["waypoints"] = json::parse("[[0, 0, 2, 1], [4, 6, 2, 1], [8, 9, 2, 1]]");
    const ScenarioLoad load = parse(j);
    ASSERT_TRUE(load.ok()) << load.error;
    ASSERT_EQ(load.warnings.size(), 2u);
    EXPECT_CONTAINS(load.warnings[0], ("the target passes through `world.obstacles[0]`"));
    EXPECT_CONTAINS(load.warnings[1], ("the target's path leaves the world's bounds"));
}

TEST(Scenario, BadJsonAndMissingFilesAreErrors) {
    EXPECT_CONTAINS(parse_scenario("{ \"name\": ", "bad.json").error, ("bad.json: invalid JSON: "));
    EXPECT_EQ(parse_scenario("[1]", "a.json").error,
              "a.json: expected a JSON object at the top level, got array");
    EXPECT_EQ(load_scenario_file("/nonexistent/x.json").error,
              "/nonexistent/x.json: cannot open the file");
}

TEST(Scenario, TheDocumentedExamplesParseWithoutWarnings) {
    int count = 0;
    for (const auto& entry :
         std::filesystem::directory_iterator(std::string(KESTREL_SOURCE_DIR) + "/docs/scenarios")) {
        if (entry.path().extension() != ".json") continue;
        const ScenarioLoad load = load_scenario_file(entry.path().string());
        EXPECT_TRUE(load.ok()) << load.error;
        EXPECT_TRUE(load.warnings.empty()) << entry.path() << ": " << load.warnings.front();
        if (load.ok()) {
            EXPECT_EQ(load.scenario->name, entry.path().stem().string());
        }
        ++count;
    }
    EXPECT_GE(count, 3);
}

TEST(Scenario, DefaultScenarioIsThePapersMediumCase) {
    const Scenario s = default_scenario();
    std::vector<std::string> warnings;
    EXPECT_EQ(check_scenario(s, warnings), "");
    EXPECT_TRUE(warnings.empty());
    EXPECT_EQ(s.seed, 1u);
    EXPECT_DOUBLE_EQ(s.duration_s, 40.0);
    ASSERT_TRUE(s.world.random_forest.has_value());
    EXPECT_EQ(s.world.random_forest->count, 140);
    EXPECT_DOUBLE_EQ(s.target.random.mean_speed, 1.5);
    EXPECT_DOUBLE_EQ(s.target.random.max_speed, 2.9);
    EXPECT_EQ(s.uav.start, Eigen::Vector3d(-1.5, 0, 1.5));
}

TEST(Scenario, BuildsAForestAroundTheTargetsPathDeterministically) {
    // The default scenario with a sparser forest: 140 obstacles do not all fit beside the
    // target's path and the generator then spends all its tries (~0.2 s), too slow for qemu.
    Scenario s = default_scenario();
    s.world.random_forest->count = 60;
    const ScenarioSetup a = build_scenario(s);
    const ScenarioSetup b = build_scenario(s);
    EXPECT_EQ(a.world.placed(), 60);
    ASSERT_EQ(a.world.placed(), b.world.placed());
    for (int i = 0; i < a.world.placed(); ++i) {
        EXPECT_EQ(a.world.obstacles()[i].center, b.world.obstacles()[i].center);
    }
    // The target starts at the origin heading +x, stays inside and in free space.
    EXPECT_LT((a.target->position(0.0) - Eigen::Vector3d(0, 0, 1.2)).norm(), 1e-12);
    const Eigen::Vector3d early = a.target->position(1.0) - a.target->position(0.0);
    EXPECT_LT(std::fabs(std::atan2(early.y(), early.x())), 0.3);
    for (double t = 0.0; t <= s.duration_s; t += 0.1) {
        const Eigen::Vector3d p = a.target->position(t);
        EXPECT_GE(a.world.distance_2d(p.head<2>()), 0.45) << t;
        EXPECT_LT(std::fabs(p.x()), 9.0);
        EXPECT_LT(std::fabs(p.y()), 9.0);
        EXPECT_EQ(p, b.target->position(t));
    }
    EXPECT_GE(a.world.distance_2d(s.uav.start.head<2>()), 1.0);
}

TEST(Scenario, BuildsExplicitObstaclesAndWaypointTargets) {
    const ScenarioLoad load = load_scenario_file(std::string(KESTREL_SOURCE_DIR) +
                                                 "/docs/scenarios/corridor-waypoints.json");
    ASSERT_TRUE(load.ok()) << load.error;
    const ScenarioSetup setup = build_scenario(*load.scenario);
    EXPECT_EQ(setup.world.placed(), 4);
    EXPECT_EQ(setup.target->position(9.0), Eigen::Vector3d(1.0, 0.5, 1.2)) << "a stop";
    EXPECT_EQ(setup.target->position(30.0), Eigen::Vector3d(8.0, -1.0, 1.2));
    // Explicit obstacles plus a forest that keeps off them.
    Scenario s = *load.scenario;
    s.world.random_forest = RandomForestSpec{};
    s.world.random_forest->count = 6;
    const ScenarioSetup mixed = build_scenario(s);
    EXPECT_GT(mixed.world.placed(), 4);
    for (int i = 4; i < mixed.world.placed(); ++i) {
        for (int k = 0; k < 4; ++k) {
            EXPECT_GT(obstacle_gap(mixed.world.obstacles()[i], mixed.world.obstacles()[k]), 0.0);
        }
    }
}

}  // namespace
}  // namespace kestrel::sim
