// The scenario format's `faults` section: every type parses, every bad field is rejected with
// the parser's file/field message, and the example files load.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "platform_linux/sim/scenario.hpp"

namespace kestrel::sim {
namespace {

using nlohmann::json;

json with_faults(const json& faults) {
    json j = json::parse(R"({ "name": "f", "duration_s": 10,
      "world": { "bounds_min": [-5, -5, 0], "bounds_max": [5, 5, 3] },
      "target": { "random": {} }, "uav": { "start": [0, 0, 1] } })");
    j["faults"] = faults;
    return j;
}

std::string error_of(const json& faults) {
    const ScenarioLoad load = parse_scenario(with_faults(faults).dump(), "f.json");
    EXPECT_FALSE(load.ok());
    return load.error;
}

json every_type() {
    return json::parse(R"([
      {"type": "detection_dropout", "start_s": 1, "duration_s": 2, "probability": 0.5},
      {"type": "detection_outliers", "start_s": 1, "duration_s": 2, "rate": 0.3, "distance_m": 5},
      {"type": "target_hidden", "start_s": 2, "duration_s": 3},
      {"type": "depth_missing", "start_s": 0, "duration_s": 1},
      {"type": "depth_nan", "start_s": 1, "duration_s": 1, "share": 1},
      {"type": "heartbeat_loss", "start_s": 4, "duration_s": 2.5},
      {"type": "odometry_jump", "start_s": 3, "offset": [1, -2, 0.5]},
      {"type": "planner_failure", "start_s": 2, "duration_s": 1},
      {"type": "uart_corruption", "start_s": 0, "duration_s": 5, "byte_error_rate": 0.001,
       "byte_loss_rate": 0}
    ])");
}

TEST(FaultParse, EveryTypeParsesWithItsFields) {
    const ScenarioLoad load = parse_scenario(with_faults(every_type()).dump(), "f.json");
    ASSERT_TRUE(load.ok()) << load.error;
    const std::vector<FaultSpec>& f = load.scenario->faults;
    ASSERT_EQ(f.size(), 9u);
    EXPECT_EQ(f[0].type, FaultType::kDetectionDropout);
    EXPECT_DOUBLE_EQ(f[0].probability, 0.5);
    EXPECT_DOUBLE_EQ(f[0].start_s, 1.0);
    EXPECT_DOUBLE_EQ(f[0].duration_s, 2.0);
    EXPECT_DOUBLE_EQ(f[1].rate, 0.3);
    EXPECT_DOUBLE_EQ(f[1].distance_m, 5.0);
    EXPECT_EQ(f[2].type, FaultType::kTargetHidden);
    EXPECT_TRUE(f[2].active(2.0));
    EXPECT_TRUE(f[2].active(4.99));
    EXPECT_FALSE(f[2].active(5.0));
    EXPECT_FALSE(f[2].active(1.99));
    EXPECT_DOUBLE_EQ(f[4].share, 1.0);
    EXPECT_DOUBLE_EQ(f[5].duration_s, 2.5);
    EXPECT_EQ(f[6].type, FaultType::kOdometryJump);
    EXPECT_EQ(f[6].offset, Eigen::Vector3d(1, -2, 0.5));
    EXPECT_DOUBLE_EQ(f[6].duration_s, 0.0);
    EXPECT_EQ(f[7].type, FaultType::kPlannerFailure);
    EXPECT_DOUBLE_EQ(f[8].byte_error_rate, 0.001);
    EXPECT_DOUBLE_EQ(f[8].byte_loss_rate, 0.0);
    for (const FaultSpec& s : f) EXPECT_NE(std::string(to_string(s.type)), "unknown");
    // The simulator warns that it cannot apply the UART fault.
    const std::vector<std::string> w = sim_ignored_fault_warnings(f);
    ASSERT_EQ(w.size(), 1u);
    EXPECT_NE(w[0].find("faults[8] (uart_corruption): ignored by the simulator"),
              std::string::npos);
}

TEST(FaultParse, EmptyListIsNoFaults) {
    const ScenarioLoad load = parse_scenario(with_faults(json::array()).dump(), "f.json");
    ASSERT_TRUE(load.ok()) << load.error;
    EXPECT_TRUE(load.scenario->faults.empty());
}

TEST(FaultParse, BadSectionAndTypeAreRejected) {
    EXPECT_EQ(error_of(json::object()),
              "f.json: field `faults`: expected an array of fault objects, got object");
    EXPECT_EQ(error_of(json::array({1})),
              "f.json: field `faults[0]`: expected an object, got number");
    EXPECT_EQ(error_of(json::parse(R"([{"start_s": 1, "duration_s": 1}])")),
              "f.json: field `faults[0].type`: missing (required: a fault type: detection_dropout, "
              "detection_outliers, target_hidden, depth_missing, depth_nan, heartbeat_loss, "
              "odometry_jump, planner_failure, uart_corruption)");
    EXPECT_EQ(error_of(json::parse(R"([{"type": "gremlins", "start_s": 1, "duration_s": 1}])")),
              "f.json: field `faults[0].type`: expected one of detection_dropout, "
              "detection_outliers, target_hidden, depth_missing, depth_nan, heartbeat_loss, "
              "odometry_jump, planner_failure, uart_corruption");
    EXPECT_NE(error_of(json::parse(R"([{"type": 3, "start_s": 1, "duration_s": 1}])"))
                  .find("field `faults[0].type`: expected one of"),
              std::string::npos);
}

// Each bad field of each type: the message names the field (with the fault's index) and what
// was expected.
TEST(FaultParse, EveryBadFieldIsNamed) {
    struct Case {
        std::size_t index;  // into every_type()
        const char* field;
        json value;  // null: remove the field
        const char* message;
    };
    const Case cases[] = {
        {2, "start_s", nullptr, "field `faults[2].start_s`: missing (required: a number >= 0)"},
        {2, "start_s", -1, "field `faults[2].start_s`: expected a number >= 0"},
        {2, "start_s", "1", "field `faults[2].start_s`: expected a number >= 0, got string"},
        {2, "duration_s", nullptr,
         "field `faults[2].duration_s`: missing (required: a number > 0)"},
        {2, "duration_s", 0, "field `faults[2].duration_s`: expected a number > 0"},
        {0, "probability", nullptr,
         "field `faults[0].probability`: missing (required: a number in [0, 1])"},
        {0, "probability", 1.5, "field `faults[0].probability`: expected a number in [0, 1]"},
        {0, "probability", true,
         "field `faults[0].probability`: expected a number in [0, 1], got boolean"},
        {1, "rate", -0.1, "field `faults[1].rate`: expected a number in [0, 1]"},
        {1, "distance_m", 0, "field `faults[1].distance_m`: expected a number > 0"},
        {1, "distance_m", nullptr,
         "field `faults[1].distance_m`: missing (required: a number > 0)"},
        {4, "share", 2, "field `faults[4].share`: expected a number in [0, 1]"},
        {4, "share", nullptr, "field `faults[4].share`: missing (required: a number in [0, 1])"},
        {6, "offset", json::array({1, 2}),
         "field `faults[6].offset`: expected an array of 3 numbers [x, y, z]"},
        {6, "offset", nullptr,
         "field `faults[6].offset`: missing (required: an array of 3 numbers [x, y, z])"},
        {6, "offset", json::array({1, "a", 2}),
         "field `faults[6].offset`: expected an array of 3 numbers [x, y, z], got string"},
        {8, "byte_error_rate", 1.01,
         "field `faults[8].byte_error_rate`: expected a number in [0, 1]"},
        {8, "byte_loss_rate", nullptr,
         "field `faults[8].byte_loss_rate`: missing (required: a number in [0, 1])"},
        // Fields another type takes, or none takes, are unknown here.
        {2, "probability", 0.5,
         "field `faults[2].probability`: unknown field for target_hidden (known here: type, "
         "start_s, duration_s)"},
        {6, "duration_s", 1,
         "field `faults[6].duration_s`: unknown field for odometry_jump (known here: type, "
         "start_s, offset)"},
        {0, "probabilty", 0.5,
         "field `faults[0].probabilty`: unknown field for detection_dropout (known here: type, "
         "start_s, duration_s, probability)"},
    };
    for (const Case& c : cases) {
        json faults = every_type();
        if (c.value.is_null()) {
            faults[c.index].erase(c.field);
        } else {
            faults[c.index][c.field] = c.value;
        }
        EXPECT_EQ(error_of(faults), std::string("f.json: ") + c.message) << c.field;
    }
}

TEST(FaultParse, ExampleFilesLoad) {
    const char* names[] = {"detection-dropout", "detection-outliers", "target-hidden",
                           "depth-missing",     "depth-nan",          "heartbeat-loss",
                           "odometry-jump",     "planner-failure",    "uart-corruption"};
    for (const char* name : names) {
        const std::string path =
            std::string(KESTREL_SOURCE_DIR) + "/docs/scenarios/faults/" + name + ".json";
        const ScenarioLoad load = load_scenario_file(path);
        ASSERT_TRUE(load.ok()) << load.error;
        EXPECT_TRUE(load.warnings.empty()) << name;
        EXPECT_EQ(load.scenario->faults.size(), 1u) << name;
    }
}

}  // namespace
}  // namespace kestrel::sim
