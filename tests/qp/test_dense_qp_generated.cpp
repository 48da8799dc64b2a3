#ifndef EIGEN_RUNTIME_NO_MALLOC
#define EIGEN_RUNTIME_NO_MALLOC
#endif

// Self-consistency of kestrel::qp::DenseQp on many generated problems, with duplicate, parallel
// and opposite constraint rows and bad scaling. There is no oracle here: the KKT residuals
// certify each answer (x is unique because H is positive definite).

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "alloc_guard.hpp"
#include "qp/dense_qp.hpp"
#include "qp_test_tolerances.hpp"

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using kestrel::qp::DenseQp;
using kestrel::qp::QpOptions;
using kestrel::qp::QpStatus;

using Solver = DenseQp<12, 8, 32>;
constexpr int kMaxIneq = 32;
using kestrel::qp::test::kKktTolerance;
using kestrel::qp::test::kSameAnswerTolerance;

// Portable deterministic generator (std distributions differ between standard libraries).
class SplitMix {
  public:
    explicit SplitMix(uint64_t seed) : state_(seed) {}
    double uniform() {  // [0, 1)
        state_ += 0x9E3779B97F4A7C15ull;
        uint64_t z = state_;
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
    }
    double symmetric() { return 2.0 * uniform() - 1.0; }
    int below(int n) { return static_cast<int>(uniform() * n); }

  private:
    uint64_t state_;
};

struct Problem {
    int nv = 0, ne = 0, ni = 0;
    MatrixXd H, A, C;
    VectorXd f, b, d, feasible_point;
};

Problem generated_problem(SplitMix& rng, int trial) {
    Problem p;
    p.nv = 1 + trial % 12;
    const int n = p.nv;
    p.ne = rng.below(std::min(n - 1, 3) + 1);
    const int base_ineq = rng.below(2 * n + 1);
    // Per-variable scales up to 1e+-2 in a third of the trials: entries then span 1e-4..1e4.
    VectorXd scale = VectorXd::Ones(n);
    if (trial % 3 == 2) {
        for (int i = 0; i < n; ++i) scale(i) = std::pow(10.0, 2.0 * rng.symmetric());
    }
    MatrixXd M(n, n);
    for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) M(i, j) = rng.symmetric();
    }
    const MatrixXd D = scale.asDiagonal().inverse();
    p.H = D * (M.transpose() * M + 0.05 * n * MatrixXd::Identity(n, n)) * D;
    p.H = 0.5 * (p.H + p.H.transpose()).eval();
    VectorXd x_feas(n), target(n);
    for (int i = 0; i < n; ++i) {
        x_feas(i) = scale(i) * rng.symmetric();
        target(i) = x_feas(i) + 4.0 * scale(i) * rng.symmetric();
    }
    p.f = -(p.H * target);
    p.A.resize(p.ne, n);
    for (int i = 0; i < p.ne; ++i) {
        for (int j = 0; j < n; ++j) p.A(i, j) = rng.symmetric() / scale(j);
    }
    p.b = p.A * x_feas;
    // Base rows, then copies: exact duplicates, scaled parallels, looser parallels, and opposite
    // rows that pinch the feasible set to a slab.
    std::vector<VectorXd> rows;
    std::vector<double> rhs;
    for (int i = 0; i < base_ineq; ++i) {
        VectorXd c(n);
        for (int j = 0; j < n; ++j) c(j) = rng.symmetric() / scale(j);
        rows.push_back(c);
        rhs.push_back(c.dot(x_feas) + (rng.uniform() < 0.5 ? 0.0 : rng.uniform()));
    }
    const int copies = base_ineq == 0 ? 0 : rng.below(base_ineq + 1);
    for (int k = 0; k < copies && static_cast<int>(rows.size()) < kMaxIneq; ++k) {
        const size_t source = static_cast<size_t>(rng.below(base_ineq));
        const double factor = 0.5 + 2.0 * rng.uniform();
        switch (rng.below(4)) {
            case 0:
                rows.push_back(rows[source]);
                rhs.push_back(rhs[source]);
                break;
            case 1:
                rows.push_back(factor * rows[source]);
                rhs.push_back(factor * rhs[source]);
                break;
            case 2:
                rows.push_back(rows[source]);
                rhs.push_back(rhs[source] + rng.uniform());
                break;
            default:
                rows.push_back(-rows[source]);
                rhs.push_back(-rows[source].dot(x_feas) + 0.1 * rng.uniform());
                break;
        }
    }
    p.ni = static_cast<int>(rows.size());
    p.C.resize(p.ni, n);
    p.d.resize(p.ni);
    for (int i = 0; i < p.ni; ++i) {
        p.C.row(i) = rows[static_cast<size_t>(i)].transpose();
        p.d(i) = rhs[static_cast<size_t>(i)];
    }
    p.feasible_point = x_feas;
    return p;
}

Solver::Result solve(const Problem& p, const QpOptions& options = QpOptions{},
                     const Solver::ActiveSet* warm = nullptr,
                     const Solver::Vector* fallback = nullptr) {
    auto solver = std::make_unique<Solver>();
    Solver::Result result;
    kestrel::test::NoHeapScope no_heap("qp solve");
    if (solver->factor(p.H) == QpStatus::Optimal) {
        solver->solve(p.f, p.A, p.b, p.C, p.d, options, result, warm, fallback);
    }
    return result;
}

double max_relative_kkt(const Problem& p, const Solver::Result& r) {
    return kestrel::qp::compute_kkt_report(p.H, p.f, p.A, p.b, p.C, p.d, r.x, r.eq_multipliers,
                                           r.ineq_multipliers)
        .max_relative();
}

bool is_feasible(const Problem& p, const Solver::Vector& x) {
    const VectorXd zero_eq = VectorXd::Zero(p.ne), zero_ineq = VectorXd::Zero(p.ni);
    return kestrel::qp::compute_kkt_report(p.H, p.f, p.A, p.b, p.C, p.d, x, zero_eq, zero_ineq)
               .relative_primal_feasibility <= kKktTolerance;
}

double relative_difference(const Solver::Vector& a, const Solver::Vector& reference) {
    return (a - reference).cwiseAbs().maxCoeff() / (1.0 + reference.cwiseAbs().maxCoeff());
}

TEST(DenseQpGenerated, KktWarmStartAndCapOnManyDegenerateProblems) {
    constexpr int kTrials = 600;
    SplitMix rng(0x5EEDu);
    int total_iterations = 0, worst_iterations = 0;
    double worst_kkt = 0.0;
    for (int trial = 0; trial < kTrials; ++trial) {
        const Problem p = generated_problem(rng, trial);
        SCOPED_TRACE("generated problem " + std::to_string(trial));
        const Solver::Result cold = solve(p);
        ASSERT_EQ(cold.status, QpStatus::Optimal);
        const double kkt = max_relative_kkt(p, cold);
        EXPECT_LE(kkt, kKktTolerance);
        worst_kkt = std::max(worst_kkt, kkt);
        total_iterations += cold.iterations;
        worst_iterations = std::max(worst_iterations, cold.iterations);

        const Solver::Result again = solve(p);
        EXPECT_EQ(again.x, cold.x) << "not deterministic";
        EXPECT_EQ(again.iterations, cold.iterations);

        const Solver::Result warm = solve(p, QpOptions{}, &cold.active_set);
        ASSERT_EQ(warm.status, QpStatus::Optimal);
        EXPECT_LE(relative_difference(warm.x, cold.x), kSameAnswerTolerance);
        EXPECT_LE(warm.iterations, cold.iterations);
        Solver::ActiveSet everything;
        for (int i = 0; i < p.ni; ++i) everything.push(i);
        const Solver::Result wrong = solve(p, QpOptions{}, &everything);
        ASSERT_EQ(wrong.status, QpStatus::Optimal);
        EXPECT_LE(relative_difference(wrong.x, cold.x), 1e-8);
        EXPECT_LE(max_relative_kkt(p, wrong), kKktTolerance);

        const Solver::Vector fallback = p.feasible_point;
        for (int cap = 0; cap < cold.iterations; cap += 2) {
            QpOptions options;
            options.max_iterations = cap;
            const Solver::Result capped = solve(p, options, nullptr, &fallback);
            EXPECT_EQ(capped.status, QpStatus::IterationLimit);
            EXPECT_LE(capped.iterations, cap);
            ASSERT_TRUE(capped.has_feasible_point);
            EXPECT_TRUE(is_feasible(p, capped.x)) << "cap " << cap;
        }

        // The same constraints plus a contradictory row can have no solution.
        if (p.ni > 0 && p.ni < kMaxIneq) {
            Problem infeasible = p;
            infeasible.ni = p.ni + 1;
            infeasible.C.conservativeResize(p.ni + 1, p.nv);
            infeasible.d.conservativeResize(p.ni + 1);
            infeasible.C.row(p.ni) = -p.C.row(0);
            infeasible.d(p.ni) = -p.d(0) - 0.5;
            EXPECT_EQ(solve(infeasible).status, QpStatus::Infeasible);
        }
    }
    std::printf(
        "[ info     ] generated: %d problems, iterations mean %.2f max %d, worst KKT %.2e\n",
        kTrials, total_iterations / static_cast<double>(kTrials), worst_iterations, worst_kkt);
}

}  // namespace
