#pragma once

// Vocabulary shared by the dense QP solver and its callers: status codes, options and the KKT
// residual report. Kept free of Eigen so that logging code can use it cheaply.

#include <limits>

namespace kestrel::qp {

enum class QpStatus {
    Optimal,         // KKT point found; x is the unique minimiser (H is positive definite).
    IterationLimit,  // Work budget spent; see Result::has_feasible_point before using x.
    Infeasible,      // The constraints admit no point; x must not be used.
    BadInput,        // NaN/Inf, size over capacity, H not positive definite, inconsistent A x = b.
};

const char* to_string(QpStatus status);

struct QpOptions {
    // Work budget: number of dual active-set steps (each adds or drops one inequality) in the
    // main loop. The start-up (equalities plus a warm-start set, at most nv factor updates and
    // nv drops) is bounded by the problem size and not counted.
    int max_iterations = 100;
    // An inactive inequality c.x <= d is violated when c.x - d > tol * (sum_j |c_j x_j| + |d|),
    // i.e. beyond what rounding in evaluating the row could explain.
    double feasibility_tolerance = 1e-12;
    // A constraint normal n is treated as linearly dependent on the active normals when the part
    // of L^-1 n orthogonal to them is below this fraction of |L^-1 n| (H = L L^T).
    double dependence_tolerance = 1e-10;
    // Per-row relative tolerance (same scale as above) for: consistency of dependent equalities,
    // and accepting a point as feasible at the iteration cap (iterate or caller's fallback).
    double acceptance_tolerance = 1e-9;
};

// KKT residuals of a candidate (x, lambda, mu) for
//   min 1/2 x'Hx + f'x  s.t.  A x = b, C x <= d,  with Lagrangian 1/2 x'Hx + f'x
//   + lambda'(A x - b) + mu'(C x - d).
// All norms are infinity norms (matrix norm = largest absolute row sum). Relative versions:
//   stationarity   / (|H||x| + |f| + |A||lambda| + |C||mu| + 1)
//   feasibility    / (|A||x| + |b| + |C||x| + |d| + 1)
//   complementarity/ (|mu| (|C||x| + |d|) + 1)
//   dual sign      / (|mu| + 1)
// Fields are +inf when the report could not be computed (inconsistent sizes, rejected input).
struct KktReport {
    static constexpr double kUnknown = std::numeric_limits<double>::infinity();

    double stationarity = kUnknown;        // |Hx + f + A'lambda + C'mu|
    double primal_feasibility = kUnknown;  // max(|Ax - b|, max(Cx - d)+)
    double complementarity = kUnknown;     // max_i |mu_i (Cx - d)_i|
    double dual_sign = kUnknown;           // max_i (-mu_i)+
    double relative_stationarity = kUnknown;
    double relative_primal_feasibility = kUnknown;
    double relative_complementarity = kUnknown;
    double relative_dual_sign = kUnknown;

    double max_relative() const {
        double worst = relative_stationarity;
        if (relative_primal_feasibility > worst) worst = relative_primal_feasibility;
        if (relative_complementarity > worst) worst = relative_complementarity;
        if (relative_dual_sign > worst) worst = relative_dual_sign;
        return worst;
    }
};

}  // namespace kestrel::qp
