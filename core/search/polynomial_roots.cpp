#include "search/polynomial_roots.hpp"

#include <algorithm>
#include <cmath>

#include "math/constants.hpp"

namespace kestrel::search {

namespace {

using kestrel::math::kPi;

int solve_quadratic(double c2, double c1, double c0, double roots[2]) {
    if (c2 == 0.0) {
        if (c1 == 0.0) return 0;
        roots[0] = -c0 / c1;
        return 1;
    }
    const double disc = c1 * c1 - 4.0 * c2 * c0;
    if (disc < 0.0) return 0;
    // The cancellation-free form: q = -(c1 + sign(c1) sqrt(disc)) / 2.
    const double s = std::sqrt(disc);
    const double q = -0.5 * (c1 + (c1 >= 0.0 ? s : -s));
    if (q == 0.0) {
        roots[0] = 0.0;
        return 1;
    }
    roots[0] = q / c2;
    roots[1] = c0 / q;
    return 2;
}

double polish_cubic(double a, double b, double c, double x) {
    // Monic x^3 + a x^2 + b x + c.
    for (int i = 0; i < 2; ++i) {
        const double f = ((x + a) * x + b) * x + c;
        const double df = (3.0 * x + 2.0 * a) * x + b;
        if (df == 0.0) break;
        x -= f / df;
    }
    return x;
}

}  // namespace

int solve_cubic(double c3, double c2, double c1, double c0, double roots[3]) {
    const double scale = std::max({std::fabs(c3), std::fabs(c2), std::fabs(c1), std::fabs(c0)});
    if (scale == 0.0 || !std::isfinite(scale)) return 0;
    if (std::fabs(c3) <= 1e-12 * scale) return solve_quadratic(c2, c1, c0, roots);
    const double a = c2 / c3, b = c1 / c3, c = c0 / c3;
    const double q = (a * a - 3.0 * b) / 9.0;
    const double r = (2.0 * a * a * a - 9.0 * a * b + 27.0 * c) / 54.0;
    const double q3 = q * q * q;
    int count = 0;
    if (r * r < q3) {
        const double theta = std::acos(std::clamp(r / std::sqrt(q3), -1.0, 1.0));
        const double m = -2.0 * std::sqrt(q);
        roots[0] = m * std::cos(theta / 3.0) - a / 3.0;
        roots[1] = m * std::cos((theta + 2.0 * kPi) / 3.0) - a / 3.0;
        roots[2] = m * std::cos((theta - 2.0 * kPi) / 3.0) - a / 3.0;
        count = 3;
    } else {
        const double big = -std::copysign(std::cbrt(std::fabs(r) + std::sqrt(r * r - q3)), r);
        const double small = big == 0.0 ? 0.0 : q / big;
        roots[0] = big + small - a / 3.0;
        count = 1;
    }
    for (int i = 0; i < count; ++i) roots[i] = polish_cubic(a, b, c, roots[i]);
    return count;
}

int solve_depressed_quartic(double p, double q, double r, double roots[4]) {
    int count = 0;
    const double scale = std::max({std::fabs(p) * std::fabs(p), std::fabs(r), 1e-300});
    if (std::fabs(q) <= 1e-14 * std::pow(scale, 0.75)) {
        // Biquadratic: y^2 = x.
        double squares[2];
        const int n = solve_quadratic(1.0, p, r, squares);
        for (int i = 0; i < n; ++i) {
            if (squares[i] < 0.0) continue;
            const double y = std::sqrt(squares[i]);
            roots[count++] = y;
            roots[count++] = -y;
        }
    } else {
        // Ferrari: the resolvent 8m^3 + 8p m^2 + (2p^2 - 8r) m - q^2 = 0 has a positive root.
        double cubic_roots[3];
        const int n = solve_cubic(8.0, 8.0 * p, 2.0 * p * p - 8.0 * r, -q * q, cubic_roots);
        double m = 0.0;
        for (int i = 0; i < n; ++i) m = std::max(m, cubic_roots[i]);
        if (m <= 0.0) return 0;
        const double s = std::sqrt(2.0 * m);
        double quad[2];
        const int n1 = solve_quadratic(1.0, -s, 0.5 * p + m + q / (2.0 * s), quad);
        for (int i = 0; i < n1; ++i) roots[count++] = quad[i];
        const int n2 = solve_quadratic(1.0, s, 0.5 * p + m - q / (2.0 * s), quad);
        for (int i = 0; i < n2; ++i) roots[count++] = quad[i];
    }
    for (int i = 0; i < count; ++i) {
        double x = roots[i];
        for (int k = 0; k < 2; ++k) {
            const double f = ((x * x + p) * x + q) * x + r;
            const double df = (4.0 * x * x + 2.0 * p) * x + q;
            if (df == 0.0) break;
            x -= f / df;
        }
        roots[i] = x;
    }
    return count;
}

}  // namespace kestrel::search
