#include "search/obvp.hpp"

#include <cmath>

#include "search/polynomial_roots.hpp"

namespace kestrel::search {

namespace {

struct ObvpTerms {
    double a;  // 4 sum(v0^2 + v0 v1 + v1^2)
    double b;  // 12 sum(d (v0 + v1))
    double c;  // 12 sum(d^2)
};

ObvpTerms terms(const Eigen::Vector3d& p0, const Eigen::Vector3d& v0, const Eigen::Vector3d& p1,
                const Eigen::Vector3d& v1) {
    const Eigen::Vector3d d = p1 - p0;
    return {4.0 * (v0.squaredNorm() + v0.dot(v1) + v1.squaredNorm()), 12.0 * d.dot(v0 + v1),
            12.0 * d.squaredNorm()};
}

double cost_at(const ObvpTerms& k, double rho, double t) {
    return rho * t + k.a / t - k.b / (t * t) + k.c / (t * t * t);
}

}  // namespace

double obvp_cost_at(const Eigen::Vector3d& p0, const Eigen::Vector3d& v0, const Eigen::Vector3d& p1,
                    const Eigen::Vector3d& v1, double rho, double t) {
    return cost_at(terms(p0, v0, p1, v1), rho, t);
}

ObvpCost obvp_min_cost(const Eigen::Vector3d& p0, const Eigen::Vector3d& v0,
                       const Eigen::Vector3d& p1, const Eigen::Vector3d& v1, double rho) {
    const ObvpTerms k = terms(p0, v0, p1, v1);
    if (k.c == 0.0) {
        // Same position: J = rho T + a / T, least at T = sqrt(a / rho) (T = 0 if also at rest).
        if (k.a == 0.0) return {0.0, 0.0};
        const double t = std::sqrt(k.a / rho);
        return {2.0 * std::sqrt(k.a * rho), t};
    }
    double roots[4];
    const int n = solve_depressed_quartic(-k.a / rho, 2.0 * k.b / rho, -3.0 * k.c / rho, roots);
    ObvpCost best{0.0, 0.0};
    bool found = false;
    for (int i = 0; i < n; ++i) {
        if (!(roots[i] > 0.0)) continue;
        const double j = cost_at(k, rho, roots[i]);
        if (!found || j < best.cost) {
            best = {j, roots[i]};
            found = true;
        }
    }
    if (!found) {
        // The quartic's constant term is negative, so a positive root exists; reaching here
        // means round-off lost it. Newton from above the largest root bound recovers it.
        double t = 1.0 + std::fabs(k.a / rho) + std::fabs(2.0 * k.b / rho) + 3.0 * k.c / rho;
        for (int i = 0; i < 60; ++i) {
            const double f = ((rho * t * t - k.a) * t + 2.0 * k.b) * t - 3.0 * k.c;
            const double df = (4.0 * rho * t * t - 2.0 * k.a) * t + 2.0 * k.b;
            if (df == 0.0) break;
            t -= f / df;
        }
        best = {cost_at(k, rho, t), t};
    }
    return best;
}

ObvpInput obvp_input(const Eigen::Vector3d& p0, const Eigen::Vector3d& v0,
                     const Eigen::Vector3d& p1, const Eigen::Vector3d& v1, double t) {
    // p(T) = p0 + v0 T + a0 T^2/2 + j T^3/6 and v(T) = v0 + a0 T + j T^2/2 solved for a0, j.
    const Eigen::Vector3d dp = p1 - p0 - v0 * t;
    const Eigen::Vector3d dv = v1 - v0;
    ObvpInput input;
    input.jerk = dv * (6.0 / (t * t)) - dp * (12.0 / (t * t * t));
    input.a0 = dp * (6.0 / (t * t)) - dv * (2.0 / t);
    return input;
}

}  // namespace kestrel::search
