#include "platform_linux/sim/report_html.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

#include "platform_linux/common/percentile.hpp"
#include "platform_linux/sim/svg_plot.hpp"

namespace kestrel::sim {

namespace {

using svg::Axes;
using svg::esc;
using svg::num;
using svg::open_svg;
using svg::write_axes;

// Colours by state integer (tuned to tracker::TrackerState's order: idle grey, takeoff cyan,
// waiting olive, tracking green, relocating orange, hold purple, emergency red, land brown,
// pilot pink); the target is blue, which no state uses.
constexpr const char* kStateColours[] = {"#7f7f7f", "#17becf", "#bcbd22", "#2ca02c", "#ff7f0e",
                                         "#9467bd", "#d62728", "#8c564b", "#e377c2", "#393b79"};
constexpr const char* kTargetColour = "#1f77b4";
constexpr int kHistogramBins = 25;

const char* state_colour(int state) {
    constexpr int n = static_cast<int>(sizeof kStateColours / sizeof kStateColours[0]);
    return kStateColours[((state % n) + n) % n];
}

bool finite_xy(const Eigen::Vector3d& p) { return std::isfinite(p.x()) && std::isfinite(p.y()); }

// Evenly strided indices into `valid` (both ends kept) plus every `keep` index, at most
// max_points in all; `keep` is dropped when it alone would take more than half the budget.
std::vector<std::size_t> decimate(const std::vector<std::size_t>& valid,
                                  std::vector<std::size_t> keep, std::size_t max_points) {
    if (valid.size() <= max_points) return valid;
    if (keep.size() > max_points / 2) keep.clear();
    const std::size_t budget = max_points - keep.size();
    const std::size_t stride = (valid.size() - 1 + budget - 2) / (budget - 1);
    std::vector<std::size_t> out = keep;
    for (std::size_t i = 0; i < valid.size(); i += stride) out.push_back(valid[i]);
    out.push_back(valid.back());
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
}

std::vector<std::size_t> finite_samples(const MissionTrace& trace, bool vehicle) {
    std::vector<std::size_t> v;
    for (std::size_t i = 0; i < trace.samples.size(); ++i) {
        const TraceSample& s = trace.samples[i];
        if (finite_xy(vehicle ? s.vehicle : s.target) && std::isfinite(s.t)) v.push_back(i);
    }
    return v;
}

// Consecutive samples sharing a state, as [begin, end) index runs.
struct StateRun {
    int state = 0;
    std::size_t begin = 0, end = 0;
};
std::vector<StateRun> state_runs(const std::vector<TraceSample>& samples) {
    std::vector<StateRun> runs;
    for (std::size_t i = 0; i < samples.size(); ++i) {
        if (runs.empty() || runs.back().state != samples[i].state) {
            runs.push_back({samples[i].state, i, i + 1});
        } else {
            runs.back().end = i + 1;
        }
    }
    return runs;
}

void write_marker(std::ostream& out, const Axes& a, const Eigen::Vector3d& p, bool start,
                  const char* colour) {
    if (start) {
        out << "<circle class=\"marker\" cx=\"" << num(a.px(p.x())) << "\" cy=\""
            << num(a.py(p.y())) << "\" r=\"6\" stroke=\"" << colour << "\"/>\n";
    } else {
        out << "<rect class=\"marker\" x=\"" << num(a.px(p.x()) - 5) << "\" y=\""
            << num(a.py(p.y()) - 5) << "\" width=\"10\" height=\"10\" fill=\"" << colour
            << "\" stroke=\"#000\"/>\n";
    }
}

void write_map(std::ostream& out, const MissionTrace& trace) {
    // The view: the arena, grown to show whatever lies outside it.
    Eigen::Vector2d lo = trace.bounds_min.head<2>(), hi = trace.bounds_max.head<2>();
    const bool arena_ok = lo.allFinite() && hi.allFinite() && (hi - lo).minCoeff() > 0;
    if (!arena_ok) lo = hi = Eigen::Vector2d::Zero();
    for (const TraceSample& s : trace.samples) {
        for (const Eigen::Vector3d* p : {&s.vehicle, &s.target}) {
            if (finite_xy(*p)) lo = lo.cwiseMin(p->head<2>()), hi = hi.cwiseMax(p->head<2>());
        }
    }
    if ((hi - lo).minCoeff() < 1.0)
        lo -= Eigen::Vector2d::Constant(1), hi += Eigen::Vector2d::Constant(1);
    lo -= Eigen::Vector2d::Constant(0.5);
    hi += Eigen::Vector2d::Constant(0.5);
    const double scale = std::min(640.0 / (hi.x() - lo.x()), 640.0 / (hi.y() - lo.y()));
    Axes a{lo.x(),
           hi.x(),
           lo.y(),
           hi.y(),
           50,
           10,
           (hi.x() - lo.x()) * scale,
           (hi.y() - lo.y()) * scale};
    open_svg(out, a.left + a.width + 10, a.top + a.height + 40, "top-down map");
    out << "<rect class=\"plotbg\" x=\"" << num(a.left) << "\" y=\"" << num(a.top) << "\" width=\""
        << num(a.width) << "\" height=\"" << num(a.height) << "\"/>\n";
    write_axes(out, a, "x (m)", "y (m)");
    out << "<g class=\"obstacle\">\n";
    for (const Obstacle& o : trace.obstacles) {
        if (!o.center.allFinite()) continue;
        if (o.shape == ObstacleShape::kCylinder) {
            out << "<circle cx=\"" << num(a.px(o.center.x())) << "\" cy=\""
                << num(a.py(o.center.y())) << "\" r=\"" << num(o.radius * scale) << "\"/>\n";
        } else {
            out << "<rect x=\"" << num(a.px(o.center.x() - o.half_size.x())) << "\" y=\""
                << num(a.py(o.center.y() + o.half_size.y())) << "\" width=\""
                << num(2 * o.half_size.x() * scale) << "\" height=\""
                << num(2 * o.half_size.y() * scale) << "\"/>\n";
        }
    }
    out << "</g>\n";
    if (arena_ok) {
        out << "<rect class=\"arena\" x=\"" << num(a.px(trace.bounds_min.x())) << "\" y=\""
            << num(a.py(trace.bounds_max.y())) << "\" width=\""
            << num((trace.bounds_max.x() - trace.bounds_min.x()) * scale) << "\" height=\""
            << num((trace.bounds_max.y() - trace.bounds_min.y()) * scale) << "\"/>\n";
    }
    const std::vector<std::size_t> target =
        decimate(finite_samples(trace, false), {}, kMaxPointsPerSeries);
    if (!target.empty()) {
        out << "<polyline class=\"target\" stroke=\"" << kTargetColour << "\" points=\"";
        for (std::size_t i : target)
            out << a.pt(trace.samples[i].target.x(), trace.samples[i].target.y());
        out << "\"/>\n";
    }
    // The vehicle, over the target: one polyline per run of a state, joined to the next run's
    // first point.
    const std::vector<std::size_t> valid = finite_samples(trace, true);
    std::vector<std::size_t> changes;
    for (std::size_t k = 1; k < valid.size(); ++k) {
        if (trace.samples[valid[k]].state != trace.samples[valid[k - 1]].state) {
            changes.push_back(valid[k - 1]);
            changes.push_back(valid[k]);
        }
    }
    const std::vector<std::size_t> path = decimate(valid, changes, kMaxPointsPerSeries);
    for (std::size_t k = 0; k + 1 < path.size();) {
        const int state = trace.samples[path[k]].state;
        out << "<polyline class=\"vehicle\" stroke=\"" << state_colour(state) << "\" points=\"";
        do {
            out << a.pt(trace.samples[path[k]].vehicle.x(), trace.samples[path[k]].vehicle.y());
            ++k;
        } while (k + 1 < path.size() && trace.samples[path[k]].state == state);
        out << a.pt(trace.samples[path[k]].vehicle.x(), trace.samples[path[k]].vehicle.y())
            << "\"/>\n";
    }
    if (!target.empty()) {
        write_marker(out, a, trace.samples[target.front()].target, true, kTargetColour);
        write_marker(out, a, trace.samples[target.back()].target, false, kTargetColour);
    }
    if (!path.empty()) {
        write_marker(out, a, trace.samples[path.front()].vehicle, true, "#000");
        write_marker(out, a, trace.samples[path.back()].vehicle, false, "#000");
    }
    out << "</svg>\n";
}

void write_legend(std::ostream& out, const MissionTrace& trace) {
    std::vector<int> states;
    std::vector<std::size_t> counts;
    for (const TraceSample& s : trace.samples) {
        const auto it = std::find(states.begin(), states.end(), s.state);
        if (it == states.end()) {
            states.push_back(s.state);
            counts.push_back(1);
        } else {
            ++counts[static_cast<std::size_t>(it - states.begin())];
        }
    }
    out << "<ul class=\"legend\">\n<li><span class=\"swatch dashed\" style=\"border-color:"
        << kTargetColour
        << "\"></span>target path</li>\n<li class=\"note\">UAV path by tracker state "
           "(share of samples):</li>\n";
    for (std::size_t i = 0; i < states.size(); ++i) {
        out << "<li><span class=\"swatch\" style=\"background:" << state_colour(states[i])
            << "\"></span>UAV: " << esc(trace.state_name(states[i])) << " <span class=\"note\">"
            << num(100.0 * static_cast<double>(counts[i]) /
                   static_cast<double>(trace.samples.size()))
            << " %</span></li>\n";
    }
    out << "<li><span class=\"dot\"></span>start &nbsp;<span class=\"square\"></span>end "
           "(black: UAV, blue: target)</li>\n"
           "<li><span class=\"swatch obst\"></span>obstacle &nbsp;"
           "<span class=\"swatch arena\"></span>arena bounds</li>\n</ul>\n";
}

void write_distance(std::ostream& out, const MissionTrace& trace) {
    std::vector<std::size_t> valid;
    double d_max = trace.tracking_distance_m, below = 0;
    for (std::size_t i = 0; i < trace.samples.size(); ++i) {
        const TraceSample& s = trace.samples[i];
        if (!std::isfinite(s.t) || !std::isfinite(s.horizontal_distance)) continue;
        valid.push_back(i);
        d_max = std::max(d_max, s.horizontal_distance);
        if (s.horizontal_distance < trace.tracking_distance_m) ++below;
    }
    if (valid.empty()) {
        out << "<p class=\"note\">No samples.</p>\n";
        return;
    }
    out << "<p>Share of time below " << num(trace.tracking_distance_m) << " m: <b>"
        << num(100.0 * below / static_cast<double>(valid.size())) << " %</b> (" << valid.size()
        << " samples).</p>\n";
    const double t0 = trace.samples[valid.front()].t, t1 = trace.samples[valid.back()].t;
    Axes a{t0, t1 > t0 ? t1 : t0 + 1, 0, d_max * 1.1, 50, 10, 900, 240};
    open_svg(out, 1000, a.top + a.height + 60, "distance to target");
    out << "<rect class=\"plotbg\" x=\"" << num(a.left) << "\" y=\"" << num(a.top) << "\" width=\""
        << num(a.width) << "\" height=\"" << num(a.height) << "\"/>\n";
    write_axes(out, a, "time (s)", "horizontal distance (m)");
    // Min and max of each bucket keep spikes that plain striding would skip.
    const std::size_t buckets = kMaxPointsPerSeries / 2;
    const std::size_t per = (valid.size() + buckets - 1) / buckets;
    out << "<polyline class=\"distance\" points=\"";
    for (std::size_t b = 0; b < valid.size(); b += per) {
        std::size_t lo = b, hi = b;
        for (std::size_t k = b; k < std::min(valid.size(), b + per); ++k) {
            const double d = trace.samples[valid[k]].horizontal_distance;
            if (d < trace.samples[valid[lo]].horizontal_distance) lo = k;
            if (d > trace.samples[valid[hi]].horizontal_distance) hi = k;
        }
        for (std::size_t k : {std::min(lo, hi), std::max(lo, hi)}) {
            out << a.pt(trace.samples[valid[k]].t, trace.samples[valid[k]].horizontal_distance);
            if (lo == hi) break;
        }
    }
    out << "\"/>\n<line class=\"threshold\" x1=\"" << num(a.left) << "\" x2=\""
        << num(a.left + a.width) << "\" y1=\"" << num(a.py(trace.tracking_distance_m)) << "\" y2=\""
        << num(a.py(trace.tracking_distance_m)) << "\"/><text class=\"thr\" x=\""
        << num(a.left + a.width - 4) << "\" y=\"" << num(a.py(trace.tracking_distance_m) - 4)
        << "\" text-anchor=\"end\">" << num(trace.tracking_distance_m) << " m threshold</text>\n";
    // The tracker state along the time axis, when it does not flicker too much to draw.
    const std::vector<StateRun> runs = state_runs(trace.samples);
    if (runs.size() <= kMaxPointsPerSeries) {
        out << "<g>";
        for (const StateRun& r : runs) {
            const double ta = trace.samples[r.begin].t;
            const double tb =
                r.end < trace.samples.size() ? trace.samples[r.end].t : trace.samples[r.end - 1].t;
            if (!std::isfinite(ta) || !std::isfinite(tb)) continue;
            out << "<rect x=\"" << num(a.px(ta)) << "\" y=\"" << num(a.top + a.height + 40)
                << "\" width=\"" << num(std::max(0.5, a.px(tb) - a.px(ta)))
                << "\" height=\"10\" fill=\"" << state_colour(r.state) << "\"><title>"
                << esc(trace.state_name(r.state)) << "</title></rect>";
        }
        out << "</g><text class=\"note\" x=\"" << num(a.left - 5) << "\" y=\""
            << num(a.top + a.height + 49) << "\" text-anchor=\"end\">state</text>\n";
    }
    out << "</svg>\n";
}

void write_histogram(std::ostream& out, const char* stage, std::vector<double> ms) {
    ms.erase(std::remove_if(ms.begin(), ms.end(), [](double v) { return !std::isfinite(v); }),
             ms.end());
    std::sort(ms.begin(), ms.end());
    const double median = platform::percentile_sorted(ms, 0.5);
    const double p99 = platform::percentile_sorted(ms, 0.99);
    const double max = ms.empty() ? 0.0 : ms.back();
    out << "<figure><figcaption><b>" << stage << "</b> — median " << num(median, 3) << " ms, p99 "
        << num(p99, 3) << " ms, max " << num(max, 3) << " ms, " << ms.size()
        << " cycles</figcaption>\n";
    Axes a{0, 1, 0, 1, 50, 10, 380, 150};
    open_svg(out, 450, a.top + a.height + 40, std::string(stage) + " planning time");
    if (max <= 0.0) {
        out << "<rect class=\"plotbg\" x=\"50\" y=\"10\" width=\"380\" height=\"150\"/><text "
               "class=\"note\" x=\"240\" y=\"90\" text-anchor=\"middle\">"
            << (ms.empty() ? "no planning cycles recorded" : "all times are zero (not measured)")
            << "</text></svg></figure>\n";
        return;
    }
    // Outliers would squeeze everything into one bar: beyond 1.5 x p99 they join the last bin.
    a.x1 = max > 2.0 * p99 && p99 > 0 ? 1.5 * p99 : max;
    std::vector<std::size_t> bins(kHistogramBins, 0);
    std::size_t clipped = 0;
    for (double v : ms) {
        const auto b = static_cast<std::size_t>(std::max(0.0, v / a.x1 * kHistogramBins));
        ++bins[std::min<std::size_t>(b, kHistogramBins - 1)];
        if (v > a.x1) ++clipped;
    }
    a.y1 = static_cast<double>(*std::max_element(bins.begin(), bins.end())) * 1.08;
    out << "<rect class=\"plotbg\" x=\"50\" y=\"10\" width=\"380\" height=\"150\"/>\n";
    write_axes(out, a, "time (ms)", "cycles", 1.0);
    const double bw = a.width / kHistogramBins;
    for (std::size_t b = 0; b < bins.size(); ++b) {
        if (bins[b] == 0) continue;
        out << "<rect class=\"bar\" x=\"" << num(a.left + bw * static_cast<double>(b) + 0.5)
            << "\" y=\"" << num(a.py(static_cast<double>(bins[b]))) << "\" width=\"" << num(bw - 1)
            << "\" height=\"" << num(a.top + a.height - a.py(static_cast<double>(bins[b])))
            << "\"/>";
    }
    out << "</svg>";
    if (clipped > 0) {
        out << "<div class=\"note\">" << clipped << " cycles above " << num(a.x1, 3)
            << " ms are counted in the last bin.</div>";
    }
    out << "</figure>\n";
}

std::string json_text(const nlohmann::json& v) {
    if (v.is_string()) return v.get<std::string>();
    if (v.is_number_float()) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%.6g", v.get<double>());
        return buf;
    }
    return v.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

void flatten(const nlohmann::json& v, const std::string& key, std::ostream& out) {
    if (v.is_object() && !v.empty()) {
        for (auto it = v.begin(); it != v.end(); ++it) {
            flatten(it.value(), key.empty() ? it.key() : key + "." + it.key(), out);
        }
        return;
    }
    out << "<tr><th>" << esc(key) << "</th><td>" << esc(json_text(v)) << "</td></tr>\n";
}

constexpr const char* kStyle = R"(<style>
body{font-family:system-ui,-apple-system,"Segoe UI",Roboto,"DejaVu Sans",sans-serif;margin:24px auto;max-width:1040px;color:#222;background:#fafafa}
h1{font-size:1.6em;margin:0 0 4px}h2{font-size:1.2em;margin:28px 0 8px;border-bottom:1px solid #ddd}
svg{max-width:100%;height:auto;display:block}
svg text{font-size:11px;fill:#333}svg text.title{font-size:12px}
.plotbg{fill:#fff}.frame{fill:none;stroke:#999}.grid line{stroke:#eee}
.obstacle circle,.obstacle rect{fill:#c9c9c9;stroke:#8a8a8a;stroke-width:1}
.arena{fill:none;stroke:#000;stroke-width:2}
polyline{fill:none;stroke-linejoin:round;stroke-linecap:round}
.target{stroke-width:1.5;stroke-dasharray:5 3}.vehicle{stroke-width:2.2}
.distance{stroke:#333;stroke-width:1.3}.threshold{stroke:#d62728;stroke-width:1.5;stroke-dasharray:6 4}
svg text.thr{fill:#d62728}circle.marker{fill:#fff;stroke-width:2.5}rect.marker{stroke-width:1.5}.bar{fill:#4c78a8}
.mapbox{display:flex;gap:20px;align-items:flex-start;flex-wrap:wrap}
.legend{flex:1 1 220px;list-style:none;padding:0;margin:8px 0;font-size:14px;line-height:1.9}
.swatch{display:inline-block;width:26px;height:4px;vertical-align:middle;margin-right:8px}
.swatch.dashed{height:0;border-top:3px dashed}.swatch.obst{height:12px;background:#c9c9c9;border:1px solid #8a8a8a}
.swatch.arena{height:12px;border:2px solid #000;background:none}
.dot,.square{display:inline-block;width:9px;height:9px;border:2px solid #000;vertical-align:middle;margin-right:4px}
.dot{border-radius:50%}.square{background:#000}
.note{color:#777;font-size:13px}svg text.note{fill:#777}
.hist{display:grid;grid-template-columns:1fr 1fr;gap:8px 24px}figure{margin:0}figcaption{font-size:13px}
table{border-collapse:collapse;font-size:13px}th,td{text-align:left;padding:3px 12px;border-bottom:1px solid #e4e4e4}
th{font-weight:600;font-family:ui-monospace,"DejaVu Sans Mono",monospace}
</style>
)";

}  // namespace

void write_report_html(const MissionTrace& trace, const nlohmann::json& summary,
                       std::ostream& out) {
    const std::string name = trace.name.empty() ? std::string("mission") : trace.name;
    out << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n"
           "<meta name=\"viewport\" "
           "content=\"width=device-width,initial-scale=1\">\n<title>Kestrel "
           "report: "
        << esc(name) << "</title>\n"
        << kStyle << "</head><body>\n<h1>Kestrel mission report: " << esc(name) << "</h1>\n";
    if (!trace.samples.empty()) {
        out << "<p class=\"note\">" << trace.samples.size() << " samples from "
            << num(trace.samples.front().t) << " s to " << num(trace.samples.back().t) << " s, "
            << trace.obstacles.size() << " obstacles, " << trace.plans.size()
            << " planning cycles.</p>\n";
    }
    out << "<h2>Top-down map</h2>\n<div class=\"mapbox\">\n";
    write_map(out, trace);
    write_legend(out, trace);
    out << "</div>\n<h2>Horizontal distance to target</h2>\n";
    write_distance(out, trace);
    out << "<h2>Planning time per stage</h2>\n";
    bool all_zero = true;
    for (const PlanTiming& p : trace.plans) {
        all_zero =
            all_zero && p.predict_ms == 0 && p.front_ms == 0 && p.back_ms == 0 && p.total_ms == 0;
    }
    if (trace.plans.empty()) {
        out << "<p class=\"note\">No planning cycles were recorded.</p>\n";
    } else if (all_zero) {
        out << "<p class=\"note\">All planning times are zero: stage timing was not measured in "
               "this run.</p>\n";
    }
    out << "<div class=\"hist\">\n";
    const auto stage = [&](double PlanTiming::*field) {
        std::vector<double> v;
        v.reserve(trace.plans.size());
        for (const PlanTiming& p : trace.plans) v.push_back(p.*field);
        return v;
    };
    write_histogram(out, "prediction", stage(&PlanTiming::predict_ms));
    write_histogram(out, "front end", stage(&PlanTiming::front_ms));
    write_histogram(out, "back end", stage(&PlanTiming::back_ms));
    write_histogram(out, "total", stage(&PlanTiming::total_ms));
    out << "</div>\n<h2>Summary</h2>\n<table>\n";
    if (summary.is_object()) {
        for (auto it = summary.begin(); it != summary.end(); ++it)
            flatten(it.value(), it.key(), out);
    } else if (!summary.is_null()) {
        flatten(summary, "(summary)", out);
    }
    out << "</table>\n</body></html>\n";
}

}  // namespace kestrel::sim
