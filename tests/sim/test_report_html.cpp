#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include "platform_linux/sim/report_html.hpp"

namespace kestrel::sim {
namespace {

// A vehicle circling 2 m from the target for the first half of the mission and 4 m for the
// second, in three states, with planning timings and three obstacles.
MissionTrace make_trace(double duration_s, double rate_hz = 10.0) {
    MissionTrace trace;
    trace.name = "circle";
    trace.bounds_min = Eigen::Vector3d(-10, -10, 0);
    trace.bounds_max = Eigen::Vector3d(10, 10, 3);
    Obstacle cylinder;
    cylinder.center = Eigen::Vector2d(2, 1);
    cylinder.radius = 0.4;
    Obstacle box;
    box.shape = ObstacleShape::kBox;
    box.center = Eigen::Vector2d(-3, 2);
    box.half_size = Eigen::Vector2d(0.5, 0.3);
    Obstacle outside = cylinder;  // partly beyond the arena: still drawn
    outside.center = Eigen::Vector2d(10, -4);
    trace.obstacles = {cylinder, box, outside};
    trace.state_names = {"Takeoff", "Tracking", "Relocating"};
    const int n = static_cast<int>(duration_s * rate_hz);
    for (int i = 0; i < n; ++i) {
        TraceSample s;
        s.t = i / rate_hz;
        const double angle = 0.2 * s.t;
        s.target = Eigen::Vector3d(6 * std::cos(angle), 6 * std::sin(angle), 1.2);
        const double offset = i < n / 2 ? 2.0 : 4.0;
        s.vehicle =
            s.target - Eigen::Vector3d(offset * std::cos(angle), offset * std::sin(angle), 0);
        s.horizontal_distance = offset;
        s.state = i < n / 10 ? 0 : (i / 50) % 4 == 3 ? 2 : 1;
        s.target_visible = true;
        trace.samples.push_back(s);
        PlanTiming p;
        p.t = s.t;
        p.predict_ms = 0.05 + 0.01 * (i % 7);
        p.front_ms = 0.2 + 0.03 * (i % 11);
        p.back_ms = 0.3 + 0.02 * (i % 13);
        p.total_ms = p.predict_ms + p.front_ms + p.back_ms;
        trace.plans.push_back(p);
    }
    return trace;
}

nlohmann::json make_summary() {
    return {{"tracking_rate", 0.5},
            {"collisions", 0},
            {"name", "circle"},
            {"states", {{"Tracking", 0.8}, {"Takeoff", 0.1}}},
            {"timing", {{"plan_ms", {{"median", 0.6}, {"p99", 0.9}}}, {"overruns", 0}}}};
}

std::string render(const MissionTrace& trace, const nlohmann::json& summary = make_summary()) {
    std::ostringstream out;
    write_report_html(trace, summary, out);
    return out.str();
}

std::size_t count(const std::string& text, const std::string& what) {
    std::size_t n = 0;
    for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) {
        ++n;
    }
    return n;
}

TEST(ReportHtml, HasAnSvgPerPlotAndTheLegendsStates) {
    const std::string html = render(make_trace(40));
    EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
    EXPECT_EQ(count(html, "<svg"), 6u);  // map, distance, four stage histograms
    EXPECT_EQ(count(html, "</svg>"), 6u);
    for (const char* stage : {"prediction", "front end", "back end", "total"}) {
        EXPECT_NE(html.find(stage), std::string::npos) << stage;
    }
    for (const char* state : {"UAV: Takeoff", "UAV: Tracking", "UAV: Relocating"}) {
        EXPECT_NE(html.find(state), std::string::npos) << state;
    }
    EXPECT_EQ(count(html, "class=\"target\""), 1u);
    EXPECT_GE(count(html, "class=\"vehicle\""), 3u);
    EXPECT_EQ(count(html, "class=\"arena\""), 1u);
    EXPECT_EQ(count(html, "<circle cx="), 2u);  // two cylinders
    EXPECT_EQ(count(html, "class=\"marker\""), 4u);
    EXPECT_NE(html.find("3.0 m threshold"), std::string::npos);
}

TEST(ReportHtml, ReportsTheShareOfTimeBelowTheThreshold) {
    const std::string html = render(make_trace(40));
    EXPECT_NE(html.find("Share of time below 3.0 m: <b>50.0 %</b>"), std::string::npos);
}

TEST(ReportHtml, TabulatesEverySummaryKeyFlattened) {
    const std::string html = render(make_trace(10));
    for (const char* key : {"<th>tracking_rate</th><td>0.5</td>", "<th>collisions</th><td>0</td>",
                            "<th>name</th><td>circle</td>", "<th>states.Tracking</th>",
                            "<th>timing.plan_ms.median</th><td>0.6</td>",
                            "<th>timing.plan_ms.p99</th>", "<th>timing.overruns</th>"}) {
        EXPECT_NE(html.find(key), std::string::npos) << key;
    }
}

TEST(ReportHtml, IsSelfContained) {
    std::string html = render(make_trace(40));
    const std::string svg_ns = "http://www.w3.org/2000/svg";
    for (std::size_t at = html.find(svg_ns); at != std::string::npos; at = html.find(svg_ns)) {
        html.erase(at, svg_ns.size());
    }
    EXPECT_EQ(html.find("http"), std::string::npos);
    for (const char* external : {"<script", "<link", "<img", "@import", "url(", "src="}) {
        EXPECT_EQ(html.find(external), std::string::npos) << external;
    }
}

TEST(ReportHtml, EscapesEveryString) {
    MissionTrace trace = make_trace(10);
    trace.name = "forest <&> \"quoted\"";
    trace.state_names[1] = "Track<&>ing";
    nlohmann::json summary = make_summary();
    summary["k<&>"] = "v<&>";
    summary["timing"]["a<b"] = 1;
    const std::string html = render(trace, summary);
    EXPECT_EQ(html.find("<&>"), std::string::npos);
    EXPECT_EQ(html.find("a<b"), std::string::npos);
    EXPECT_NE(html.find("forest &lt;&amp;&gt; &quot;quoted&quot;"), std::string::npos);
    EXPECT_NE(html.find("Track&lt;&amp;&gt;ing"), std::string::npos);
    EXPECT_NE(html.find("<th>k&lt;&amp;&gt;</th><td>v&lt;&amp;&gt;</td>"), std::string::npos);
    EXPECT_NE(html.find("<th>timing.a&lt;b</th>"), std::string::npos);
}

TEST(ReportHtml, NotesZeroAndMissingTimings) {
    MissionTrace trace = make_trace(10);
    for (PlanTiming& p : trace.plans) p = PlanTiming{p.t, 0, 0, 0, 0};
    const std::string zero = render(trace);
    EXPECT_NE(zero.find("stage timing was not measured"), std::string::npos);
    EXPECT_EQ(count(zero, "all times are zero"), 4u);
    EXPECT_EQ(count(zero, "<svg"), 6u);
    trace.plans.clear();
    const std::string none = render(trace);
    EXPECT_NE(none.find("No planning cycles were recorded"), std::string::npos);
    EXPECT_EQ(count(none, "<svg"), 6u);
}

// Every points="..." attribute of polylines with the given class, as a total point count.
std::size_t polyline_points(const std::string& html, const std::string& cls, std::size_t& lines) {
    std::size_t points = 0;
    lines = 0;
    const std::string tag = "<polyline class=\"" + cls + "\"";
    for (std::size_t at = html.find(tag); at != std::string::npos; at = html.find(tag, at + 1)) {
        const std::size_t begin = html.find("points=\"", at) + 8;
        const std::size_t end = html.find('"', begin);
        points += count(html.substr(begin, end - begin), ",");
        ++lines;
    }
    return points;
}

TEST(ReportHtml, LongMissionStaysSmallAndDecimated) {
    const MissionTrace trace = make_trace(400);  // 4000 samples, 4000 planning cycles
    const std::string html = render(trace);
    EXPECT_LT(html.size(), 1500000u);
    std::size_t lines = 0;
    EXPECT_LE(polyline_points(html, "target", lines), kMaxPointsPerSeries);
    EXPECT_EQ(lines, 1u);
    EXPECT_LE(polyline_points(html, "distance", lines), kMaxPointsPerSeries);
    // Each run's polyline repeats the next run's first point.
    const std::size_t vehicle = polyline_points(html, "vehicle", lines);
    EXPECT_LE(vehicle, kMaxPointsPerSeries + lines);
    EXPECT_GT(vehicle, kMaxPointsPerSeries / 2);
}

TEST(ReportHtml, SurvivesBadAndEmptyInput) {
    MissionTrace trace = make_trace(10);
    trace.samples[5].vehicle.x() = std::numeric_limits<double>::quiet_NaN();
    trace.samples[6].horizontal_distance = std::numeric_limits<double>::infinity();
    trace.samples[7].state = 42;  // no name: shown by number
    trace.plans[3].total_ms = std::numeric_limits<double>::quiet_NaN();
    const std::string html = render(trace, nlohmann::json::array({1, "x"}));
    EXPECT_EQ(html.find("nan"), std::string::npos);
    EXPECT_EQ(html.find("inf"), std::string::npos);
    EXPECT_NE(html.find("state 42"), std::string::npos);
    EXPECT_NE(html.find("<th>(summary)</th>"), std::string::npos);
    const std::string empty = render(MissionTrace{}, nlohmann::json::object());
    EXPECT_EQ(count(empty, "<svg"), 5u);  // no distance plot without samples
    EXPECT_NE(empty.find("No samples"), std::string::npos);
}

}  // namespace
}  // namespace kestrel::sim
