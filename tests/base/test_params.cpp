#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

#include "board_config.hpp"
#include "params/params.hpp"

namespace kestrel {
namespace {

Status parse(const std::string& text, Params& params, ParamParseError& error) {
    return parse_params(text.data(), text.size(), params, error);
}

TEST(Params, DefaultsComeFromTheSchema) {
    const Params params;
    EXPECT_EQ(params.predict_degree, 5);
    EXPECT_DOUBLE_EQ(params.predict_regularizer_weight, 15.0);
    EXPECT_FALSE(params.predict_pin_latest);
    const std::size_t index = find_param("predict_degree", std::strlen("predict_degree"));
    ASSERT_LT(index, param_count());
    EXPECT_EQ(param_spec(index).type, ParamType::kInt);
    EXPECT_DOUBLE_EQ(param_value(params, index), 5.0);
}

TEST(Params, ParsesValuesCommentsAndBlankLines) {
    Params params;
    ParamParseError error;
    const std::string text =
        "# comment\n\n  predict_degree 7  # trailing\r\npredict_pin_latest true\n"
        "predict_horizon_s 1.5";
    ASSERT_EQ(parse(text, params, error), Status::kOk) << error.reason;
    EXPECT_EQ(params.predict_degree, 7);
    EXPECT_TRUE(params.predict_pin_latest);
    EXPECT_DOUBLE_EQ(params.predict_horizon_s, 1.5);
    EXPECT_DOUBLE_EQ(params.predict_time_weight, 1.2);  // untouched
}

struct BadLine {
    const char* text;
    std::size_t line;
    Status status;
    const char* name;
};

TEST(Params, RejectsBadLinesNamingTheLine) {
    const BadLine cases[] = {
        {"predict_degree 5\nno_such_param 1\n", 2, Status::kUnknownName, "no_such_param"},
        {"predict_degree five\n", 1, Status::kParseError, "predict_degree"},
        {"predict_degree 5.5\n", 1, Status::kParseError, "predict_degree"},
        {"predict_degree 9\n", 1, Status::kInvalidArgument, "predict_degree"},
        {"\n\npredict_horizon_s nan\n", 3, Status::kParseError, "predict_horizon_s"},
        {"predict_horizon_s 1e400\n", 1, Status::kParseError, "predict_horizon_s"},
        {"predict_pin_latest yes\n", 1, Status::kParseError, "predict_pin_latest"},
        {"predict_degree\n", 1, Status::kParseError, "predict_degree"},
        {"predict_degree 5 6\n", 1, Status::kParseError, "predict_degree"},
        {"predict_max_speed -1\n", 1, Status::kInvalidArgument, "predict_max_speed"},
    };
    for (const BadLine& c : cases) {
        Params params;
        ParamParseError error;
        EXPECT_EQ(parse(c.text, params, error), c.status) << c.text;
        EXPECT_EQ(error.line, c.line) << c.text;
        EXPECT_STREQ(error.name, c.name) << c.text;
        EXPECT_STRNE(error.reason, "") << c.text;
    }
}

TEST(Params, GarbageBytesAreAnErrorNotACrash) {
    std::string garbage;
    for (int i = 0; i < 4096; ++i) garbage.push_back(static_cast<char>((i * 131 + 7) % 256));
    Params params;
    ParamParseError error;
    EXPECT_NE(parse(garbage, params, error), Status::kOk);
    EXPECT_GT(error.line, 0u);
}

TEST(Params, EveryBoardDefaultsFileParses) {
    for (const char* board : {"sitl_x86_64", "jetson_orin_nx", "rpi4"}) {
        const std::string path =
            std::string(KESTREL_SOURCE_DIR) + "/boards/" + board + "/defaults.params";
        std::ifstream file(path);
        ASSERT_TRUE(file) << path;
        std::stringstream text;
        text << file.rdbuf();
        Params params;
        ParamParseError error;
        EXPECT_EQ(parse(text.str(), params, error), Status::kOk)
            << path << ":" << error.line << ": " << error.reason;
    }
}

TEST(Params, BuiltBoardDefaultsFitItsCapacities) {
    const std::string path =
        std::string(KESTREL_SOURCE_DIR) + "/boards/" + board::kName + "/defaults.params";
    std::ifstream file(path);
    ASSERT_TRUE(file) << path;
    std::stringstream text;
    text << file.rdbuf();
    Params params;
    ParamParseError error;
    ASSERT_EQ(parse(text.str(), params, error), Status::kOk);
    EXPECT_LE(static_cast<std::size_t>(params.predict_window), board::kObservationQueue);
}

}  // namespace
}  // namespace kestrel
