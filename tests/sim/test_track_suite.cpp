// The `track` benchmark suite: shard arithmetic, merging shard files, determinism, bad flags.
// Missions are kept tiny (the simple scenario, 2 missions of 3 s) so the test stays fast.
//
// kestrel_bench's sources are not a library: the two files the suite needs are compiled into
// this test. If the bench ever becomes a library, link it instead and drop these includes.
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <set>
#include <sstream>

#include "platform_linux/bench/suite_track.hpp"
#include "platform_linux/common/params_file.hpp"

namespace kestrel::bench {
namespace {

struct SuiteRun {
    int rc = -1;
    nlohmann::json rows = nlohmann::json::array();
    std::string text;
};

SuiteRun run_track(std::vector<std::string> flags) {
    std::ostringstream text;
    SuiteArgs args;
    args.extra = std::move(flags);
    args.text = &text;
    SuiteRun r;
    r.rc = run_track_suite(args, r.rows);
    r.text = text.str();
    return r;
}

nlohmann::json without_wall_clock(const nlohmann::json& rows) {
    nlohmann::json out = nlohmann::json::array();
    for (const nlohmann::json& row : rows) {
        nlohmann::json kept = nlohmann::json::object();
        for (const auto& [key, value] : row.items())
            if (!track_key_is_wall_clock(key)) kept[key] = value;
        out.push_back(kept);
    }
    return out;
}

std::vector<nlohmann::json> read_lines(const std::string& path) {
    std::ifstream in(path);
    std::vector<nlohmann::json> lines;
    for (std::string line; std::getline(in, line);) lines.push_back(nlohmann::json::parse(line));
    return lines;
}

std::string scratch(const std::string& name) {
    return (::testing::TempDir() + "track_" + std::to_string(::getpid()) + "_") + name;
}

const std::vector<std::string> kTiny = {"--scenario", "simple",     "--missions",
                                        "2",          "--duration", "3"};

std::vector<std::string> tiny(std::vector<std::string> more) {
    std::vector<std::string> flags = kTiny;
    flags.insert(flags.end(), more.begin(), more.end());
    return flags;
}

// One whole run on two threads and the same two missions as two shards, flown once per suite.
class TrackSuiteSlow : public ::testing::Test {
  protected:
    static void SetUpTestSuite() {
        whole = new SuiteRun(run_track(tiny({"--jobs", "2", "--missions-out", scratch("whole")})));
        shard0 = new SuiteRun(run_track(tiny({"--shard", "0/2", "--missions-out", scratch("s0")})));
        shard1 = new SuiteRun(run_track(tiny({"--shard", "1/2", "--missions-out", scratch("s1")})));
    }
    static void TearDownTestSuite() {
        delete whole;
        delete shard0;
        delete shard1;
        for (const char* f : {"whole", "s0", "s1", "bad"}) std::remove(scratch(f).c_str());
    }
    static SuiteRun* whole;
    static SuiteRun* shard0;
    static SuiteRun* shard1;
};

SuiteRun* TrackSuiteSlow::whole = nullptr;
SuiteRun* TrackSuiteSlow::shard0 = nullptr;
SuiteRun* TrackSuiteSlow::shard1 = nullptr;

TEST(TrackShards, ParseAndPartition) {
    TrackShard shard;
    std::string error;
    ASSERT_TRUE(parse_track_shard("1/3", shard, error)) << error;
    EXPECT_EQ(shard.index, 1);
    EXPECT_EQ(shard.count, 3);
    for (const char* bad : {"3/3", "-1/2", "1/0", "1", "a/b", "1/2x", "/2", "1/"}) {
        EXPECT_FALSE(parse_track_shard(bad, shard, error)) << bad;
        EXPECT_NE(error.find("--shard"), std::string::npos) << error;
    }
    // Every mission is in exactly one shard, whatever the shard count.
    for (int n = 1; n <= 5; ++n) {
        for (int k = 0; k < 23; ++k) {
            int owners = 0;
            for (int i = 0; i < n; ++i) owners += TrackShard{i, n}.contains(k) ? 1 : 0;
            EXPECT_EQ(owners, 1) << "mission " << k << " of " << n << " shards";
        }
    }
    // Seeds depend on the scenario and the mission only, and never repeat.
    std::set<std::uint64_t> seeds;
    for (int s = 0; s < 3; ++s)
        for (int k = 0; k < 300; ++k) seeds.insert(track_mission_seed(s, k));
    EXPECT_EQ(seeds.size(), 900u);
}

TEST_F(TrackSuiteSlow, RunsAndWritesOneLinePerMission) {
    ASSERT_EQ(whole->rc, 0) << whole->text;
    ASSERT_EQ(whole->rows.size(), 1u);
    const nlohmann::json& row = whole->rows[0];
    for (const char* key :
         {"scenario", "missions", "tracking_rate", "tracking_rate_min", "collisions",
          "missions_with_collision", "t_front_ms_median", "t_back_ms_median", "t_total_ms_median",
          "t_total_ms_p99", "min_clearance_m", "sim_speed_x_real_time"})
        EXPECT_TRUE(row.contains(key)) << key;
    EXPECT_EQ(row["scenario"], "simple");
    EXPECT_EQ(row["missions"], 2);
    EXPECT_GT(row["planning_cycles"].get<int>(), 0);
    EXPECT_NE(whole->text.find("98.2%"), std::string::npos) << whole->text;  // the paper's r_t

    const auto lines = read_lines(scratch("whole"));
    ASSERT_EQ(lines.size(), 2u);
    for (int k = 0; k < 2; ++k) {
        EXPECT_EQ(lines[k]["mission"], k);  // in mission order, though flown on two threads
        EXPECT_EQ(lines[k]["seed"], track_mission_seed(0, k));
        EXPECT_TRUE(lines[k].contains("t_total_ms_p99"));
    }
    const auto s0 = read_lines(scratch("s0"));
    const auto s1 = read_lines(scratch("s1"));
    ASSERT_EQ(s0.size(), 1u);
    ASSERT_EQ(s1.size(), 1u);
    EXPECT_EQ(s0[0]["mission"], 0);
    EXPECT_EQ(s1[0]["mission"], 1);
}

TEST_F(TrackSuiteSlow, MergeOfShardsEqualsSingleRun) {
    ASSERT_EQ(whole->rc, 0) << whole->text;
    const SuiteRun merged = run_track({"--merge", scratch("s0"), scratch("s1")});
    ASSERT_EQ(merged.rc, 0) << merged.text;
    EXPECT_EQ(without_wall_clock(merged.rows), without_wall_clock(whole->rows));
    // A run's own file merges back into exactly its rows, wall-clock figures included.
    const SuiteRun again = run_track({"--merge", scratch("whole")});
    ASSERT_EQ(again.rc, 0) << again.text;
    EXPECT_EQ(again.rows, whole->rows);
}

TEST_F(TrackSuiteSlow, DeterministicOutsideWallClockAcrossRuns) {
    ASSERT_EQ(shard0->rc, 0) << shard0->text;
    ASSERT_EQ(shard1->rc, 0) << shard1->text;
    // The shards flew the whole run's missions again, on one thread instead of two.
    const auto whole_lines = read_lines(scratch("whole"));
    const std::vector<nlohmann::json> shard_lines = {read_lines(scratch("s0")).at(0),
                                                     read_lines(scratch("s1")).at(0)};
    for (int k = 0; k < 2; ++k) {
        EXPECT_EQ(without_wall_clock(nlohmann::json::array({whole_lines[k]})),
                  without_wall_clock(nlohmann::json::array({shard_lines[k]})))
            << "mission " << k;
    }
    EXPECT_EQ(without_wall_clock(shard0->rows)[0]["tracking_rate"],
              whole_lines[0]["tracking_rate"]);
}

TEST_F(TrackSuiteSlow, BadArgumentsRejectedWithAMessage) {
    {
        std::ofstream bad(scratch("bad"));
        bad << "{\"scenario\": \"simple\", \"mission\": 0}\n";
    }
    const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
        {{"--scenario", "extreme"}, "--scenario expects"},
        {{"--scenario"}, "--scenario expects a value"},
        {{"--missions", "0"}, "--missions expects"},
        {{"--missions", "three"}, "--missions expects"},
        {{"--shard", "2/2"}, "--shard expects"},
        {{"--duration", "-1"}, "--duration expects"},
        {{"--duration", "nan"}, "--duration expects"},
        {{"--jobs", "0"}, "--jobs expects"},
        {{"--fast"}, "unknown flag --fast"},
        {{"--merge"}, "--merge expects"},
        {{"--merge", scratch("missing")}, "cannot read"},
        {{"--merge", scratch("s0"), "--missions", "3"}, "takes no --missions"},
        {{"--merge", scratch("bad")}, "not a track mission line"},
        {{"--merge", scratch("whole"), scratch("s0")}, "already read"},
    };
    for (const auto& [flags, message] : cases) {
        const SuiteRun r = run_track(flags);
        std::string joined;
        for (const std::string& f : flags) joined += f + " ";
        EXPECT_EQ(r.rc, 2) << joined;
        EXPECT_NE(r.text.find(message), std::string::npos) << joined << "-> " << r.text;
        EXPECT_TRUE(r.rows.empty()) << joined;
    }
}

// --params FILE is read in place of the board's file: its errors name it, and a run says which
// file it flew with.
TEST(TrackParams, ErrorsNameTheGivenFile) {
    {
        std::ofstream bad(scratch("bad.params"));
        bad << "# one unknown name\nno_such_param 1\n";
    }
    const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
        {{"--params"}, "--params expects a value"},
        {{"--params", scratch("missing.params")}, scratch("missing.params") + ": cannot open"},
        {{"--params", scratch("bad.params")},
         scratch("bad.params") + ":2: unknown parameter (no_such_param)"},
        {{"--merge", scratch("any"), "--params", scratch("bad.params")}, "takes no --params"},
    };
    for (const auto& [flags, message] : cases) {
        const SuiteRun r = run_track(flags);
        EXPECT_EQ(r.rc, 2) << flags[0];
        EXPECT_NE(r.text.find(message), std::string::npos) << flags[0] << " -> " << r.text;
        EXPECT_TRUE(r.rows.empty());
    }
}

TEST(TrackParams, RunFliesWithTheGivenFile) {
    const std::string copy = scratch("board.params");
    {
        std::ifstream board(platform::board_params_path());
        std::ofstream out(copy);
        out << board.rdbuf();
    }
    const SuiteRun r =
        run_track({"--scenario", "simple", "--missions", "1", "--duration", "1", "--params", copy});
    EXPECT_EQ(r.rc, 0) << r.text;
    EXPECT_NE(r.text.find("parameters " + copy), std::string::npos) << r.text;
    ASSERT_EQ(r.rows.size(), 1u);
    EXPECT_EQ(r.rows[0]["missions"], 1);
}

}  // namespace
}  // namespace kestrel::bench
