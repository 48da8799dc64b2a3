// Settings, outcome and work counters of the L-BFGS minimizer (lbfgs.hpp).
#pragma once

#include <cstdint>
#include <limits>

namespace kestrel::optim {

enum class LbfgsStatus : std::uint8_t {
    kConverged = 0,     // gradient or relative-decrease test passed
    kBudgetExhausted,   // iteration or evaluation budget reached: a normal outcome
    kLineSearchFailed,  // no decrease even along the steepest descent after a memory reset
    kNotFiniteStart,    // the cost or gradient at the starting point is NaN/Inf
    kInvalidArgument,   // dimension 0 or above the capacity, or a setting out of its domain
};

const char* to_string(LbfgsStatus status);

struct LbfgsConfig {
    int max_iterations = 100;         // accepted steps
    int max_evaluations = 400;        // cost-and-gradient calls, line-search trials included
    int max_line_search_trials = 16;  // per line search
    // Converged when max|g| <= gradient_tolerance * max(1, max|x|).
    double gradient_tolerance = 1.0e-6;
    // Converged when (f[k - decrease_past] - f[k]) <= decrease_tolerance * max(1, |f[k]|);
    // 0 disables the test.
    double decrease_tolerance = 0.0;
    int decrease_past = 3;
    double armijo = 1.0e-4;  // sufficient decrease c1
    double wolfe = 0.9;      // weak curvature c2, c1 < c2 < 1
    // Largest move of one line-search trial, max|t d| (keeps trials near a log barrier's
    // domain); infinity for none.
    double max_step = std::numeric_limits<double>::infinity();
    // A correction pair is kept only when s.y > curvature_epsilon * |s|^2 (cautious update).
    double curvature_epsilon = 1.0e-10;
};

struct LbfgsResult {
    LbfgsStatus status = LbfgsStatus::kInvalidArgument;
    double cost = std::numeric_limits<double>::infinity();  // at the returned (best) point
    double gradient_inf_norm = std::numeric_limits<double>::infinity();
    int iterations = 0;
    int evaluations = 0;
    int line_search_failures = 0;  // each one reset the memory
    int non_finite_trials = 0;     // trials whose cost or gradient was NaN/Inf (step shrunk)
    int skipped_pairs = 0;         // correction pairs refused by the curvature test
};

}  // namespace kestrel::optim
