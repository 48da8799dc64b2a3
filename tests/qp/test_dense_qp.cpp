#ifndef EIGEN_RUNTIME_NO_MALLOC
#define EIGEN_RUNTIME_NO_MALLOC
#endif

// Oracle-checked tests of kestrel::qp::DenseQp. Fixtures (tests/data/qp_fixtures.txt) come from
// scripts/gen_qp_fixtures.py with cvxopt and R quadprog answers; see the file header for the
// format. Every solver call runs with Eigen's heap allocation forbidden.

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "alloc_guard.hpp"
#include "math/constants.hpp"
#include "qp/dense_qp.hpp"
#include "qp_test_tolerances.hpp"

#ifndef KESTREL_TEST_DATA_DIR
#error "KESTREL_TEST_DATA_DIR must name the directory holding qp_fixtures.txt"
#endif

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using kestrel::qp::DenseQp;
using kestrel::qp::QpOptions;
using kestrel::qp::QpStatus;

using Solver = DenseQp<12, 8, 32>;
using kestrel::math::kNaN;

// Tolerances against the oracle: x is unique (H positive definite), multipliers may not be.
constexpr double kObjectiveTolerance = 1e-8;  // |dobj| <= tol (1 + |obj|)
constexpr double kSolutionTolerance = 1e-6;   // |dx|inf <= tol (1 + |x|inf)
using kestrel::qp::test::kKktTolerance;
using kestrel::qp::test::kSameAnswerTolerance;

struct Fixture {
    std::string name, kind, group, oracle, expect;
    int nv = 0, ne = 0, ni = 0;
    MatrixXd H, A, C;
    VectorXd f, b, d, x, lambda, mu, fallback;
    double objective = 0.0;
    std::vector<int> active;
};

std::vector<double> parse_array(std::istringstream& in, const std::string& key) {
    int count = -1;
    in >> count;
    std::vector<double> values;
    std::string token;
    while (in >> token) values.push_back(std::strtod(token.c_str(), nullptr));
    if (count < 0 || static_cast<int>(values.size()) != count) {
        ADD_FAILURE() << "bad count in array " << key;
    }
    return values;
}

MatrixXd to_matrix(const std::vector<double>& v, int rows, int cols) {
    MatrixXd m(rows, cols);
    if (static_cast<int>(v.size()) != rows * cols) {
        ADD_FAILURE() << "matrix size mismatch";
        return MatrixXd::Zero(rows, cols);
    }
    for (int i = 0; i < rows; ++i) {
        for (int j = 0; j < cols; ++j) m(i, j) = v[static_cast<size_t>(i * cols + j)];
    }
    return m;
}

VectorXd to_vector(const std::vector<double>& v) {
    VectorXd out(static_cast<Eigen::Index>(v.size()));
    for (size_t i = 0; i < v.size(); ++i) out(static_cast<Eigen::Index>(i)) = v[i];
    return out;
}

std::vector<Fixture> load_fixtures() {
    const std::string path = std::string(KESTREL_TEST_DATA_DIR) + "/qp_fixtures.txt";
    std::ifstream file(path);
    std::vector<Fixture> fixtures;
    if (!file) {
        ADD_FAILURE() << "cannot open fixture file " << path;
        return fixtures;
    }
    Fixture current;
    std::map<std::string, std::vector<double>> arrays;
    std::string line;
    while (std::getline(file, line)) {
        if (line.empty() || line[0] == '#') continue;
        std::istringstream in(line);
        std::string key;
        in >> key;
        if (key == "problem") {
            current = Fixture{};
            arrays.clear();
            in >> current.name;
        } else if (key == "kind") {
            in >> current.kind;
        } else if (key == "group") {
            in >> current.group;
        } else if (key == "oracle") {
            in >> current.oracle;
        } else if (key == "expect") {
            in >> current.expect;
        } else if (key == "dims") {
            in >> current.nv >> current.ne >> current.ni;
        } else if (key == "active") {
            int count = 0;
            in >> count;
            for (int k = 0, index = 0; k < count && in >> index; ++k) {
                current.active.push_back(index);
            }
        } else if (key == "note") {
        } else if (key == "end") {
            Fixture& f = current;
            f.H = to_matrix(arrays["H"], f.nv, f.nv);
            f.f = to_vector(arrays["f"]);
            f.A = to_matrix(arrays["A"], f.ne, f.nv);
            f.b = to_vector(arrays["b"]);
            f.C = to_matrix(arrays["C"], f.ni, f.nv);
            f.d = to_vector(arrays["d"]);
            f.x = to_vector(arrays["x"]);
            f.lambda = to_vector(arrays["lambda"]);
            f.mu = to_vector(arrays["mu"]);
            f.fallback = to_vector(arrays["fallback"]);
            const auto& obj = arrays["objective"];
            f.objective = obj.empty() ? kNaN : obj[0];
            fixtures.push_back(f);
        } else {
            arrays[key] = parse_array(in, key);
        }
    }
    return fixtures;
}

const std::vector<Fixture>& fixtures() {
    static const std::vector<Fixture> all = load_fixtures();
    return all;
}

std::vector<const Fixture*> select(const std::string& expect, const std::string& kind = "") {
    std::vector<const Fixture*> out;
    for (const Fixture& f : fixtures()) {
        if (f.expect == expect && (kind.empty() || f.kind == kind)) out.push_back(&f);
    }
    if (out.empty()) ADD_FAILURE() << "no fixtures with expect " << expect << " kind " << kind;
    return out;
}

const Fixture* find_fixture(const std::string& name) {
    for (const Fixture& f : fixtures()) {
        if (f.name == name) return &f;
    }
    ADD_FAILURE() << "missing fixture " << name;
    return nullptr;
}

// The test's own KKT residuals (same definitions as KktReport, written independently).
struct Residuals {
    double stationarity = 0, feasibility = 0, complementarity = 0, dual_sign = 0;
    double worst_relative() const {
        return std::max({stationarity, feasibility, complementarity, dual_sign});
    }
};

double inf_norm(const MatrixXd& m) {
    return m.size() == 0 ? 0.0 : m.cwiseAbs().rowwise().sum().maxCoeff();
}
double inf_norm(const VectorXd& v) { return v.size() == 0 ? 0.0 : v.cwiseAbs().maxCoeff(); }

Residuals relative_residuals(const Fixture& p, const VectorXd& x, const VectorXd& lambda,
                             const VectorXd& mu) {
    Residuals r;
    const VectorXd gradient = p.H * x + p.f + p.A.transpose() * lambda + p.C.transpose() * mu;
    const VectorXd excess = p.C * x - p.d;
    double feasibility = p.ne ? (p.A * x - p.b).cwiseAbs().maxCoeff() : 0.0;
    if (p.ni) feasibility = std::max(feasibility, excess.maxCoeff());
    const double complementarity = p.ni ? mu.cwiseProduct(excess).cwiseAbs().maxCoeff() : 0.0;
    const double dual_sign = p.ni ? std::max(0.0, -mu.minCoeff()) : 0.0;
    const double nx = inf_norm(x), nmu = inf_norm(mu);
    r.stationarity =
        inf_norm(gradient) / (inf_norm(p.H) * nx + inf_norm(p.f) +
                              inf_norm(p.A) * inf_norm(lambda) + inf_norm(p.C) * nmu + 1.0);
    r.feasibility = std::max(0.0, feasibility) /
                    (inf_norm(p.A) * nx + inf_norm(p.b) + inf_norm(p.C) * nx + inf_norm(p.d) + 1);
    r.complementarity = complementarity / (nmu * (inf_norm(p.C) * nx + inf_norm(p.d)) + 1.0);
    r.dual_sign = dual_sign / (nmu + 1.0);
    return r;
}

VectorXd to_dynamic(const Solver::Vector& v) { return VectorXd(v); }

double relative_difference(const VectorXd& a, const VectorXd& reference) {
    return (a - reference).cwiseAbs().maxCoeff() / (1.0 + inf_norm(reference));
}

struct SolveRun {
    QpStatus factor_status = QpStatus::BadInput;
    Solver::Result result;
};

SolveRun solve_fixture(const Fixture& p, const QpOptions& options = QpOptions{},
                       const Solver::ActiveSet* warm = nullptr,
                       const Solver::Vector* fallback = nullptr) {
    auto solver = std::make_unique<Solver>();
    SolveRun run;
    kestrel::test::NoHeapScope no_heap("qp solve");
    run.factor_status = solver->factor(p.H);
    if (run.factor_status != QpStatus::Optimal) {
        run.result.status = QpStatus::BadInput;
        return run;
    }
    solver->solve(p.f, p.A, p.b, p.C, p.d, options, run.result, warm, fallback);
    return run;
}

Solver::ActiveSet make_active_set(const std::vector<int>& indices) {
    Solver::ActiveSet set;
    for (int i : indices) EXPECT_TRUE(set.push(i));
    return set;
}

std::vector<int> active_list(const Solver::ActiveSet& set) {
    return std::vector<int>(set.indices.begin(), set.indices.begin() + set.count);
}

void expect_matches_oracle(const Fixture& p, const Solver::Result& r) {
    ASSERT_EQ(r.status, QpStatus::Optimal) << kestrel::qp::to_string(r.status);
    EXPECT_TRUE(r.has_feasible_point);
    const VectorXd x = to_dynamic(r.x);
    EXPECT_LE(relative_difference(x, p.x), kSolutionTolerance);
    // Objective gap from the well-conditioned form f(x) - f(x*) = g*'dx + 1/2 dx'H dx; the
    // values themselves carry rounding of order eps * (|x|'|H||x|/2 + |f|'|x|), which exceeds
    // 1e-8 |obj| when |H| is large (the prediction QPs have |H| ~ 1e9).
    const VectorXd dx = x - p.x;
    const double gap = (p.H * p.x + p.f).dot(dx) + 0.5 * dx.dot(p.H * dx);
    const double tolerance = kObjectiveTolerance * (1 + std::abs(p.objective));
    EXPECT_LE(std::abs(gap), tolerance);
    const VectorXd ax = x.cwiseAbs();
    const double magnitude = 0.5 * ax.dot(p.H.cwiseAbs() * ax) + p.f.cwiseAbs().dot(ax);
    const double rounding = 8.0 * std::numeric_limits<double>::epsilon() * magnitude;
    EXPECT_LE(std::abs(r.objective - p.objective), tolerance + rounding);
    const Residuals res = relative_residuals(p, x, r.eq_multipliers, r.ineq_multipliers);
    EXPECT_LE(res.stationarity, kKktTolerance);
    EXPECT_LE(res.feasibility, kKktTolerance);
    EXPECT_LE(res.complementarity, kKktTolerance);
    EXPECT_LE(res.dual_sign, kKktTolerance);
    // The solver's own report must agree with the independent computation.
    EXPECT_NEAR(r.kkt.max_relative(), res.worst_relative(), 1e-12);
}

bool is_feasible(const Fixture& p, const VectorXd& x) {
    const VectorXd zero_eq = VectorXd::Zero(p.ne), zero_ineq = VectorXd::Zero(p.ni);
    return relative_residuals(p, x, zero_eq, zero_ineq).feasibility <= kKktTolerance;
}

double median(std::vector<int> v) {
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// ---------------------------------------------------------------------------------------------

TEST(QpFixtures, FileLoadsWithEveryKind) {
    ASSERT_GE(fixtures().size(), 100u);
    std::map<std::string, int> per_kind;
    for (const Fixture& p : fixtures()) {
        ++per_kind[p.kind];
        EXPECT_EQ(p.f.size(), p.nv) << p.name;
        if (p.expect == "optimal") {
            EXPECT_EQ(p.x.size(), p.nv) << p.name;
        }
    }
    for (const char* kind : {"random", "prediction", "prediction_adversarial", "degenerate",
                             "infeasible", "bad_input"}) {
        EXPECT_GT(per_kind[kind], 0) << kind;
    }
}

TEST(DenseQp, ColdStartMatchesOracleOnEveryOptimalFixture) {
    const auto optimal = select("optimal");
    ASSERT_GE(optimal.size(), 90u);
    std::vector<int> prediction_iterations;
    for (const Fixture* p : optimal) {
        SCOPED_TRACE(p->name + " (oracle " + p->oracle + ")");
        const SolveRun run = solve_fixture(*p);
        expect_matches_oracle(*p, run.result);
        if (p->kind.rfind("prediction", 0) == 0) {
            prediction_iterations.push_back(run.result.iterations);
        }
    }
    ASSERT_FALSE(prediction_iterations.empty());
    std::printf("[ info     ] prediction QPs: %zu solves, iterations median %.1f max %d\n",
                prediction_iterations.size(), median(prediction_iterations),
                *std::max_element(prediction_iterations.begin(), prediction_iterations.end()));
}

TEST(DenseQp, WarmStartFromColdActiveSetGivesSameAnswerInNoMoreIterations) {
    for (const Fixture* p : select("optimal")) {
        SCOPED_TRACE(p->name);
        const SolveRun cold = solve_fixture(*p);
        ASSERT_EQ(cold.result.status, QpStatus::Optimal);
        const SolveRun warm = solve_fixture(*p, QpOptions{}, &cold.result.active_set);
        expect_matches_oracle(*p, warm.result);
        EXPECT_LE(relative_difference(to_dynamic(warm.result.x), to_dynamic(cold.result.x)),
                  kSameAnswerTolerance);
        EXPECT_LE(warm.result.iterations, cold.result.iterations);
    }
}

TEST(DenseQp, WarmStartFromOracleActiveSetGivesSameAnswer) {
    for (const Fixture* p : select("optimal")) {
        SCOPED_TRACE(p->name);
        const SolveRun cold = solve_fixture(*p);
        const Solver::ActiveSet guess = make_active_set(p->active);
        const SolveRun warm = solve_fixture(*p, QpOptions{}, &guess);
        expect_matches_oracle(*p, warm.result);
        EXPECT_LE(relative_difference(to_dynamic(warm.result.x), to_dynamic(cold.result.x)),
                  kSameAnswerTolerance);
        EXPECT_LE(warm.result.iterations, cold.result.iterations);
    }
}

TEST(DenseQp, WarmStartFromWrongActiveSetsStillGivesTheAnswer) {
    for (const Fixture* p : select("optimal")) {
        if (p->ni == 0) continue;
        SCOPED_TRACE(p->name);
        const SolveRun cold = solve_fixture(*p);
        const std::vector<int> right = active_list(cold.result.active_set);
        std::vector<int> complement, everything, reversed_half;
        for (int i = 0; i < p->ni; ++i) {
            everything.push_back(i);
            if (std::find(right.begin(), right.end(), i) == right.end()) complement.push_back(i);
        }
        for (int i = p->ni - 1; i >= p->ni / 2; --i) reversed_half.push_back(i);
        std::vector<int> with_duplicates = right;
        with_duplicates.insert(with_duplicates.end(), right.begin(), right.end());
        for (const auto* guess_list :
             {&complement, &everything, &reversed_half, &with_duplicates}) {
            const Solver::ActiveSet guess = make_active_set(*guess_list);
            const SolveRun warm = solve_fixture(*p, QpOptions{}, &guess);
            expect_matches_oracle(*p, warm.result);
        }
    }
}

TEST(DenseQp, SuccessiveWarmStartsAcrossPredictionScenarios) {
    // A tracker re-solves each cycle from the previous active set; the answer must not depend
    // on where it started.
    Solver::ActiveSet previous;
    for (const Fixture* p : select("optimal", "prediction")) {
        SCOPED_TRACE(p->name);
        const SolveRun warm = solve_fixture(*p, QpOptions{}, &previous);
        expect_matches_oracle(*p, warm.result);
        previous = warm.result.active_set;
    }
}

TEST(DenseQp, InfeasibleFixturesAreReportedInfeasible) {
    const auto infeasible = select("infeasible");
    ASSERT_GE(infeasible.size(), 8u);
    for (const Fixture* p : infeasible) {
        SCOPED_TRACE(p->name);
        const SolveRun run = solve_fixture(*p);
        EXPECT_EQ(run.factor_status, QpStatus::Optimal);
        EXPECT_EQ(run.result.status, QpStatus::Infeasible);
        EXPECT_FALSE(run.result.has_feasible_point);
        // A feasible-looking warm start must not change the verdict.
        Solver::ActiveSet all;
        for (int i = 0; i < p->ni; ++i) all.push(i);
        EXPECT_EQ(solve_fixture(*p, QpOptions{}, &all).result.status, QpStatus::Infeasible);
    }
}

TEST(DenseQp, BadInputFixturesAreRejected) {
    const auto bad = select("bad_input");
    ASSERT_GE(bad.size(), 8u);
    for (const Fixture* p : bad) {
        SCOPED_TRACE(p->name);
        const SolveRun run = solve_fixture(*p);
        EXPECT_EQ(run.result.status, QpStatus::BadInput);
        EXPECT_FALSE(run.result.has_feasible_point);
    }
}

TEST(DenseQp, FixtureIterationCapNeverReturnsAnInfeasiblePoint) {
    int capped_solves = 0;
    for (const Fixture* p : select("optimal")) {
        const SolveRun cold = solve_fixture(*p);
        if (cold.result.iterations < 2 || p->fallback.size() != p->nv) continue;
        SCOPED_TRACE(p->name);
        const Solver::Vector fallback = p->fallback;
        for (int cap = 0; cap < cold.result.iterations; ++cap) {
            QpOptions options;
            options.max_iterations = cap;
            const SolveRun with = solve_fixture(*p, options, nullptr, &fallback);
            EXPECT_EQ(with.result.status, QpStatus::IterationLimit);
            EXPECT_LE(with.result.iterations, cap);
            ASSERT_TRUE(with.result.has_feasible_point);
            EXPECT_TRUE(is_feasible(*p, to_dynamic(with.result.x))) << "cap " << cap;
            EXPECT_LE(with.result.kkt.relative_primal_feasibility, kKktTolerance);
            const SolveRun without = solve_fixture(*p, options);
            EXPECT_EQ(without.result.status, QpStatus::IterationLimit);
            if (without.result.has_feasible_point) {
                EXPECT_TRUE(is_feasible(*p, to_dynamic(without.result.x)));
            } else {
                EXPECT_EQ(inf_norm(to_dynamic(without.result.x)), 0.0);
            }
            ++capped_solves;
        }
    }
    EXPECT_GE(capped_solves, 50);
}

TEST(DenseQp, IterationCapOfOneWithAndWithoutFallback) {
    const Fixture* p = find_fixture("pred_adversarial_x_pinned");
    ASSERT_NE(p, nullptr);
    ASSERT_GT(solve_fixture(*p).result.iterations, 1);
    QpOptions options;
    options.max_iterations = 1;
    const Solver::Vector fallback = p->fallback;
    ASSERT_TRUE(is_feasible(*p, p->fallback));

    const SolveRun with = solve_fixture(*p, options, nullptr, &fallback);
    EXPECT_EQ(with.result.status, QpStatus::IterationLimit);
    EXPECT_EQ(with.result.iterations, 1);
    EXPECT_TRUE(with.result.has_feasible_point);
    EXPECT_TRUE(is_feasible(*p, to_dynamic(with.result.x)));

    const SolveRun without = solve_fixture(*p, options);
    EXPECT_EQ(without.result.status, QpStatus::IterationLimit);
    EXPECT_EQ(without.result.iterations, 1);
    EXPECT_FALSE(without.result.has_feasible_point);

    // An infeasible "fallback" is not used.
    Solver::Vector bogus = fallback;
    bogus(0) += 100.0;
    const SolveRun bad_fallback = solve_fixture(*p, options, nullptr, &bogus);
    EXPECT_FALSE(bad_fallback.result.has_feasible_point);
}

TEST(DenseQp, IterationCapHoldsOnAdversarialPredictionQp) {
    for (const Fixture* p : select("optimal", "prediction_adversarial")) {
        SCOPED_TRACE(p->name);
        const SolveRun uncapped = solve_fixture(*p);
        expect_matches_oracle(*p, uncapped.result);
        const Solver::Vector fallback = p->fallback;
        for (int cap : {1, 2, 3, 4, 5, 6, 8, 13, 21}) {
            QpOptions options;
            options.max_iterations = cap;
            const SolveRun run = solve_fixture(*p, options, nullptr, &fallback);
            EXPECT_LE(run.result.iterations, cap);
            EXPECT_TRUE(run.result.has_feasible_point);
            EXPECT_TRUE(is_feasible(*p, to_dynamic(run.result.x)));
            if (run.result.status == QpStatus::Optimal) {
                EXPECT_GE(cap, uncapped.result.iterations);
            } else {
                EXPECT_EQ(run.result.status, QpStatus::IterationLimit);
            }
        }
    }
}

TEST(DenseQp, OneFactorServesAllThreeAxes) {
    for (const std::string group : {"pred_s3", "pred_s6", "pred_adv"}) {
        std::vector<const Fixture*> axes;
        for (const Fixture& f : fixtures()) {
            if (f.group == group) axes.push_back(&f);
        }
        ASSERT_EQ(axes.size(), 3u) << group;
        auto shared = std::make_unique<Solver>();
        {
            kestrel::test::NoHeapScope no_heap("qp solve");
            ASSERT_EQ(shared->factor(axes[0]->H), QpStatus::Optimal);
        }
        for (const Fixture* p : axes) {
            SCOPED_TRACE(p->name);
            ASSERT_EQ((p->H - axes[0]->H).cwiseAbs().maxCoeff(), 0.0);
            Solver::Result result;
            {
                kestrel::test::NoHeapScope no_heap("qp solve");
                shared->solve(p->f, p->A, p->b, p->C, p->d, QpOptions{}, result);
            }
            expect_matches_oracle(*p, result);
            // Bit-identical to a solver that factored for this axis alone.
            const SolveRun fresh = solve_fixture(*p);
            EXPECT_EQ(to_dynamic(fresh.result.x), to_dynamic(result.x));
            EXPECT_EQ(fresh.result.iterations, result.iterations);
        }
    }
}

TEST(DenseQp, TargetCapacityWithFixedSizeInputs) {
    // The predictor's own instantiation: 6 control points, one pin, 18 bounds, fixed-size data.
    using PredictionQp = DenseQp<6, 1, 18>;
    for (const Fixture* p : select("optimal", "prediction")) {
        if (p->ne != 1) continue;
        SCOPED_TRACE(p->name);
        const Eigen::Matrix<double, 6, 6> H = p->H;
        const Eigen::Matrix<double, 6, 1> f = p->f;
        const Eigen::Matrix<double, 1, 6> A = p->A;
        const Eigen::Matrix<double, 1, 1> b = p->b;
        const Eigen::Matrix<double, 18, 6> C = p->C;
        const Eigen::Matrix<double, 18, 1> d = p->d;
        PredictionQp qp;
        PredictionQp::Result result;
        kestrel::test::NoHeapScope no_heap("qp solve");
        ASSERT_EQ(qp.factor(H), QpStatus::Optimal);
        ASSERT_EQ(qp.solve(f, A, b, C, d, QpOptions{}, result), QpStatus::Optimal);
        EXPECT_LE((result.x - p->x).cwiseAbs().maxCoeff(),
                  kSolutionTolerance * (1 + p->x.cwiseAbs().maxCoeff()));
    }
}

}  // namespace
