// Small SVG plotting helpers for the self-contained HTML reports: escaping, locale-free
// numbers, round axis ticks, and a data rectangle with its grid and labels.
#pragma once

#include <ostream>
#include <string>
#include <string_view>
#include <vector>

namespace kestrel::sim::svg {

std::string esc(std::string_view s);
// Fixed-point text, independent of the stream's locale.
std::string num(double v, int decimals = 1);
// About `target` round ticks covering [lo, hi], at least `min_step` apart.
std::vector<double> nice_ticks(double lo, double hi, int target, double min_step = 0.0);
int tick_decimals(const std::vector<double>& ticks);

// A data rectangle [x0, x1] x [y0, y1] drawn in the pixel box at (left, top), y pointing up.
struct Axes {
    double x0 = 0, x1 = 1, y0 = 0, y1 = 1;
    double left = 50, top = 10, width = 600, height = 200;
    double px(double x) const { return left + (x - x0) / (x1 - x0) * width; }
    double py(double y) const { return top + height - (y - y0) / (y1 - y0) * height; }
    std::string pt(double x, double y) const { return num(px(x)) + "," + num(py(y)) + " "; }
};

void open_svg(std::ostream& out, double w, double h, const std::string& label);
// Grid, tick labels and axis titles around `a`.
void write_axes(std::ostream& out, const Axes& a, const std::string& x_title,
                const std::string& y_title, double y_min_step = 0.0);

}  // namespace kestrel::sim::svg
