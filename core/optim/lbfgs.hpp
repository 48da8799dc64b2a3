// Limited-memory BFGS with a Lewis-Overton weak-Wolfe line search (bisection and doubling),
// for cost functions whose domain may be bounded (log barriers): a trial whose cost or gradient
// is NaN/Inf is treated as "too far" and the step shrinks. Work is bounded by iteration,
// evaluation and line-search trial budgets; reaching one is a normal outcome that returns the
// best point seen. All storage is in a caller-owned workspace; nothing touches the heap.
//
// The cost is any callable `double cost(const Vector& x, Vector& gradient)` with
// Vector = LbfgsWorkspace<MaxDim, History>::Vector; it fills gradient (same size as x).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

#include "optim/lbfgs_types.hpp"

namespace kestrel::optim {

inline constexpr int kMaxDecreasePast = 16;

template <std::size_t MaxDim, std::size_t History = 16>
struct LbfgsWorkspace {
    static_assert(MaxDim > 0 && History > 0, "L-BFGS needs a dimension and a history");
    static constexpr std::size_t kMaxDim = MaxDim;
    static constexpr std::size_t kHistory = History;
    using Vector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, static_cast<int>(MaxDim), 1>;

    Vector g, d, x_trial, g_trial, x_accept, g_accept, x_best, g_best;
    std::array<Vector, History> s, y;
    std::array<double, History> rho{}, alpha{};
    std::array<double, kMaxDecreasePast + 1> past{};
};

namespace detail {

inline bool lbfgs_config_ok(const LbfgsConfig& c) {
    return c.max_iterations >= 0 && c.max_evaluations >= 1 && c.max_line_search_trials >= 1 &&
           c.gradient_tolerance >= 0.0 && c.decrease_tolerance >= 0.0 && c.decrease_past >= 1 &&
           c.armijo > 0.0 && c.armijo < c.wolfe && c.wolfe < 1.0 && c.max_step > 0.0 &&
           c.curvature_epsilon >= 0.0;
}

enum class LineSearchOutcome { kAccepted, kFailed, kBudget };

}  // namespace detail

template <std::size_t MaxDim, std::size_t History, typename Cost>
LbfgsResult lbfgs_minimize(Cost& cost, typename LbfgsWorkspace<MaxDim, History>::Vector& x,
                           const LbfgsConfig& config, LbfgsWorkspace<MaxDim, History>& ws) {
    using Vector = typename LbfgsWorkspace<MaxDim, History>::Vector;
    LbfgsResult result;
    const Eigen::Index n = x.size();
    if (n < 1 || static_cast<std::size_t>(n) > MaxDim || !detail::lbfgs_config_ok(config)) {
        return result;  // kInvalidArgument
    }
    ws.g.resize(n);
    ws.g_trial.resize(n);
    double f_best = std::numeric_limits<double>::infinity();
    // Every call goes through here: counts it and remembers the best finite point.
    const auto evaluate = [&](const Vector& at, Vector& gradient) {
        ++result.evaluations;
        const double f = cost(at, gradient);
        if (!std::isfinite(f) || !gradient.allFinite()) {
            ++result.non_finite_trials;
            return std::numeric_limits<double>::infinity();
        }
        if (f < f_best) {
            f_best = f;
            ws.x_best = at;
            ws.g_best = gradient;
        }
        return f;
    };
    if (!x.allFinite()) {
        result.status = LbfgsStatus::kNotFiniteStart;
        return result;
    }
    double f = evaluate(x, ws.g);
    if (!std::isfinite(f)) {
        result.status = LbfgsStatus::kNotFiniteStart;
        return result;
    }

    double last_move = 0.0;  // max|x_{k+1} - x_k| of the last accepted step
    std::size_t pairs = 0;   // stored correction pairs
    std::size_t oldest = 0;  // ring index of the oldest pair
    const int past = std::min(config.decrease_past, kMaxDecreasePast);
    ws.past[0] = f;
    ws.d = -ws.g;
    result.status = LbfgsStatus::kBudgetExhausted;
    for (;;) {
        const double x_scale = std::max(1.0, x.template lpNorm<Eigen::Infinity>());
        if (ws.g.template lpNorm<Eigen::Infinity>() <= config.gradient_tolerance * x_scale) {
            result.status = LbfgsStatus::kConverged;
            break;
        }
        if (result.iterations >= config.max_iterations ||
            result.evaluations >= config.max_evaluations) {
            break;
        }
        double slope = ws.g.dot(ws.d);
        if (!(slope < 0.0)) {  // not a descent direction: forget the curvature history
            pairs = 0;
            ws.d = -ws.g;
            slope = -ws.g.squaredNorm();
        }
        const double d_inf = ws.d.template lpNorm<Eigen::Infinity>();
        const double t_max = config.max_step / d_inf;
        // With curvature pairs the quasi-Newton step t = 1 is well scaled. Without (the first
        // iteration, or after a reset) steepest descent has no scale: try a unit move first,
        // then the size of the last accepted move.
        double t = 1.0;
        if (pairs == 0) t = (last_move > 0.0 ? last_move : 1.0) / d_inf;
        t = std::min(t, t_max);

        // Lewis-Overton: bracket [lo, hi] on the weak Wolfe conditions; bisect once bracketed,
        // double until then (never beyond the step bound).
        detail::LineSearchOutcome outcome = detail::LineSearchOutcome::kFailed;
        double lo = 0.0;
        double hi = std::numeric_limits<double>::infinity();
        double f_accept = f;
        bool have_lo = false;
        for (int trial = 0; trial < config.max_line_search_trials; ++trial) {
            if (result.evaluations >= config.max_evaluations) {
                outcome = detail::LineSearchOutcome::kBudget;
                break;
            }
            ws.x_trial = x + t * ws.d;
            const double f_trial = evaluate(ws.x_trial, ws.g_trial);
            if (!std::isfinite(f_trial) || f_trial > f + config.armijo * t * slope) {
                hi = t;
            } else {
                ws.x_accept = ws.x_trial;
                ws.g_accept = ws.g_trial;
                f_accept = f_trial;
                have_lo = true;
                if (ws.g_trial.dot(ws.d) >= config.wolfe * slope || t >= t_max) {
                    outcome = detail::LineSearchOutcome::kAccepted;
                    break;
                }
                lo = t;
            }
            t = std::isfinite(hi) ? 0.5 * (lo + hi) : std::min(2.0 * t, t_max);
            if (std::isfinite(hi) && hi - lo <= std::numeric_limits<double>::epsilon() * hi) break;
        }
        // Out of trials with sufficient decrease but no curvature: take the decrease anyway.
        if (outcome == detail::LineSearchOutcome::kFailed && have_lo) {
            outcome = detail::LineSearchOutcome::kAccepted;
        }
        if (outcome == detail::LineSearchOutcome::kBudget) break;
        if (outcome == detail::LineSearchOutcome::kFailed) {
            ++result.line_search_failures;
            if (pairs == 0) {
                result.status = LbfgsStatus::kLineSearchFailed;
                break;
            }
            pairs = 0;  // restart from steepest descent with an empty memory
            ws.d = -ws.g;
            continue;
        }

        // Store the correction pair (cautious: only with positive curvature). The trial
        // buffers are free now and hold the candidate, so a refused pair overwrites nothing.
        ws.x_trial = ws.x_accept - x;
        ws.g_trial = ws.g_accept - ws.g;
        last_move = ws.x_trial.template lpNorm<Eigen::Infinity>();
        const double sy = ws.x_trial.dot(ws.g_trial);
        if (std::isfinite(sy) && sy > config.curvature_epsilon * ws.x_trial.squaredNorm()) {
            const std::size_t slot = (oldest + pairs) % History;
            ws.s[slot] = ws.x_trial;
            ws.y[slot] = ws.g_trial;
            ws.rho[slot] = 1.0 / sy;
            if (pairs < History) {
                ++pairs;
            } else {
                oldest = (oldest + 1) % History;
            }
        } else {
            ++result.skipped_pairs;
        }
        x = ws.x_accept;
        ws.g = ws.g_accept;
        f = f_accept;
        ++result.iterations;

        if (config.decrease_tolerance > 0.0) {
            if (result.iterations >= past) {
                const double earlier = ws.past[static_cast<std::size_t>(result.iterations % past)];
                if (earlier - f <= config.decrease_tolerance * std::max(1.0, std::abs(f))) {
                    result.status = LbfgsStatus::kConverged;
                    break;
                }
            }
            ws.past[static_cast<std::size_t>(result.iterations % past)] = f;
        }

        // Two-loop recursion: d = -H g.
        ws.d = ws.g;
        for (std::size_t k = pairs; k-- > 0;) {
            const std::size_t i = (oldest + k) % History;
            ws.alpha[i] = ws.rho[i] * ws.s[i].dot(ws.d);
            ws.d -= ws.alpha[i] * ws.y[i];
        }
        if (pairs > 0) {
            const std::size_t newest = (oldest + pairs - 1) % History;
            ws.d *= 1.0 / (ws.rho[newest] * ws.y[newest].squaredNorm());
        }
        for (std::size_t k = 0; k < pairs; ++k) {
            const std::size_t i = (oldest + k) % History;
            const double beta = ws.rho[i] * ws.y[i].dot(ws.d);
            ws.d += (ws.alpha[i] - beta) * ws.s[i];
        }
        ws.d = -ws.d;
    }
    x = ws.x_best;
    result.cost = f_best;
    result.gradient_inf_norm = ws.g_best.template lpNorm<Eigen::Infinity>();
    return result;
}

}  // namespace kestrel::optim
