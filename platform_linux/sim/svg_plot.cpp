#include "platform_linux/sim/svg_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace kestrel::sim::svg {

std::string esc(std::string_view s) {
    std::string r;
    r.reserve(s.size());
    for (const char c : s) {
        switch (c) {
            case '&':
                r += "&amp;";
                break;
            case '<':
                r += "&lt;";
                break;
            case '>':
                r += "&gt;";
                break;
            case '"':
                r += "&quot;";
                break;
            case '\'':
                r += "&#39;";
                break;
            default:
                r += c;
        }
    }
    return r;
}

std::string num(double v, int decimals) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
    return buf;
}

std::vector<double> nice_ticks(double lo, double hi, int target, double min_step) {
    if (!(hi > lo)) return {lo};
    const double raw = (hi - lo) / target;
    const double mag = std::pow(10.0, std::floor(std::log10(raw)));
    const double f = raw / mag;
    const double step = std::max(min_step, (f < 1.5 ? 1 : f < 3.5 ? 2 : f < 7.5 ? 5 : 10) * mag);
    std::vector<double> ticks;
    for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * step && ticks.size() < 40;
         v += step) {
        ticks.push_back(std::abs(v) < 1e-9 * step ? 0.0 : v);
    }
    return ticks;
}

int tick_decimals(const std::vector<double>& ticks) {
    if (ticks.size() < 2) return 1;
    return std::clamp(static_cast<int>(-std::floor(std::log10(ticks[1] - ticks[0]) + 1e-9)), 0, 6);
}

void open_svg(std::ostream& out, double w, double h, const std::string& label) {
    out << "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 " << num(w, 0) << ' '
        << num(h, 0) << "\" width=\"" << num(w, 0) << "\" role=\"img\" aria-label=\"" << esc(label)
        << "\">\n";
}

void write_axes(std::ostream& out, const Axes& a, const std::string& x_title,
                const std::string& y_title, double y_min_step) {
    const std::vector<double> xt = nice_ticks(a.x0, a.x1, 8);
    const std::vector<double> yt = nice_ticks(a.y0, a.y1, 5, y_min_step);
    const int xd = tick_decimals(xt), yd = tick_decimals(yt);
    out << "<g class=\"grid\">";
    for (double x : xt) {
        out << "<line x1=\"" << num(a.px(x)) << "\" y1=\"" << num(a.top) << "\" x2=\""
            << num(a.px(x)) << "\" y2=\"" << num(a.top + a.height) << "\"/>";
    }
    for (double y : yt) {
        out << "<line x1=\"" << num(a.left) << "\" y1=\"" << num(a.py(y)) << "\" x2=\""
            << num(a.left + a.width) << "\" y2=\"" << num(a.py(y)) << "\"/>";
    }
    out << "</g>\n<g class=\"ticks\">";
    for (double x : xt) {
        out << "<text x=\"" << num(a.px(x)) << "\" y=\"" << num(a.top + a.height + 14)
            << "\" text-anchor=\"middle\">" << num(x, xd) << "</text>";
    }
    for (double y : yt) {
        out << "<text x=\"" << num(a.left - 5) << "\" y=\"" << num(a.py(y) + 4)
            << "\" text-anchor=\"end\">" << num(y, yd) << "</text>";
    }
    out << "</g>\n<text class=\"title\" x=\"" << num(a.left + a.width / 2) << "\" y=\""
        << num(a.top + a.height + 32) << "\" text-anchor=\"middle\">" << esc(x_title)
        << "</text>\n<text class=\"title\" transform=\"translate(" << num(a.left - 38) << ','
        << num(a.top + a.height / 2) << ") rotate(-90)\" text-anchor=\"middle\">" << esc(y_title)
        << "</text>\n<rect class=\"frame\" x=\"" << num(a.left) << "\" y=\"" << num(a.top)
        << "\" width=\"" << num(a.width) << "\" height=\"" << num(a.height) << "\"/>\n";
}

}  // namespace kestrel::sim::svg
