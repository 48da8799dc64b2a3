#ifndef EIGEN_RUNTIME_NO_MALLOC
#define EIGEN_RUNTIME_NO_MALLOC
#endif

// kestrel::qp::DenseQp on hand-made inputs the fixtures cannot express: rejected input, zero
// capacities, fixed-size Eigen arguments, and the KKT report's definitions.

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <limits>

#include "alloc_guard.hpp"
#include "math/constants.hpp"
#include "qp/dense_qp.hpp"
#include "qp_test_tolerances.hpp"

namespace {

using kestrel::qp::DenseQp;
using kestrel::qp::QpOptions;
using kestrel::qp::QpStatus;

using kestrel::math::kInf;
using kestrel::math::kNaN;
using kestrel::qp::test::kKktTolerance;

struct SmallProblem {
    Eigen::Matrix3d H = (Eigen::Matrix3d() << 4, 1, 0, 1, 3, 0, 0, 0, 2).finished();
    Eigen::Vector3d f = Eigen::Vector3d(-1, -2, -3);
    Eigen::Matrix<double, 1, 3> A = Eigen::RowVector3d(1, 1, 1);
    Eigen::Matrix<double, 1, 1> b = Eigen::Matrix<double, 1, 1>::Constant(1.0);
    Eigen::Matrix<double, 2, 3> C = (Eigen::Matrix<double, 2, 3>() << 1, 0, 0, 0, 0, 1).finished();
    Eigen::Vector2d d = Eigen::Vector2d(0.5, 0.5);
};

QpStatus solve_small(const SmallProblem& s, DenseQp<3, 1, 2>::Result& result) {
    result = DenseQp<3, 1, 2>::Result{};
    DenseQp<3, 1, 2> qp;
    kestrel::test::NoHeapScope no_heap("qp solve");
    if (qp.factor(s.H) != QpStatus::Optimal) return QpStatus::BadInput;
    return qp.solve(s.f, s.A, s.b, s.C, s.d, QpOptions{}, result);
}

TEST(DenseQpBadInput, NanOrInfAnywhereIsRejected) {
    DenseQp<3, 1, 2>::Result result;
    ASSERT_EQ(solve_small(SmallProblem{}, result), QpStatus::Optimal);
    for (int where = 0; where < 6; ++where) {
        for (double poison : {kNaN, kInf, -kInf}) {
            SmallProblem s;
            switch (where) {
                case 0:
                    s.H(1, 1) = poison;
                    break;
                case 1:
                    s.f(2) = poison;
                    break;
                case 2:
                    s.A(0, 1) = poison;
                    break;
                case 3:
                    s.b(0) = poison;
                    break;
                case 4:
                    s.C(1, 0) = poison;
                    break;
                default:
                    s.d(1) = poison;
                    break;
            }
            EXPECT_EQ(solve_small(s, result), QpStatus::BadInput) << where << " " << poison;
            EXPECT_EQ(result.status, QpStatus::BadInput);
            EXPECT_FALSE(result.has_feasible_point);
        }
    }
}

TEST(DenseQpBadInput, HessianNotPositiveDefiniteOrNotSymmetric) {
    DenseQp<3, 1, 2> qp;
    kestrel::test::NoHeapScope no_heap("qp solve");
    EXPECT_EQ(qp.factor((Eigen::Matrix3d() << 1, 2, 0, 2, 1, 0, 0, 0, 1).finished()),
              QpStatus::BadInput);  // indefinite
    EXPECT_FALSE(qp.is_factored());
    EXPECT_EQ(qp.factor(Eigen::Matrix3d::Zero()), QpStatus::BadInput);  // zero
    EXPECT_EQ(qp.factor(Eigen::Vector3d(1, 1, 0).asDiagonal().toDenseMatrix()),
              QpStatus::BadInput);  // singular
    EXPECT_EQ(qp.factor(Eigen::Vector3d(1, 1, 1e-15).asDiagonal().toDenseMatrix()),
              QpStatus::BadInput);  // tiny pivot
    EXPECT_EQ(qp.factor((Eigen::Matrix3d() << 2, 1, 0, 0, 2, 0, 0, 0, 2).finished()),
              QpStatus::BadInput);  // not symmetric
    EXPECT_EQ(qp.factor(Eigen::Matrix<double, 3, 2>::Ones()), QpStatus::BadInput);
    EXPECT_EQ(qp.factor(Eigen::Vector3d(1, 1e-8, 1e4).asDiagonal().toDenseMatrix()),
              QpStatus::Optimal);  // ill-conditioned but positive definite is fine
}

TEST(DenseQpBadInput, SizesOverCapacityOrInconsistent) {
    DenseQp<3, 1, 2> qp;
    DenseQp<3, 1, 2>::Result result;
    const SmallProblem s;
    kestrel::test::NoHeapScope no_heap("qp solve");
    EXPECT_EQ(qp.factor(Eigen::Matrix4d::Identity()), QpStatus::BadInput);  // nv > MaxVars
    // Solving without a successful factor is rejected.
    EXPECT_EQ(qp.solve(s.f, s.A, s.b, s.C, s.d, QpOptions{}, result), QpStatus::BadInput);
    ASSERT_EQ(qp.factor(s.H), QpStatus::Optimal);
    const Eigen::Matrix<double, 2, 3> two_eq = Eigen::Matrix<double, 2, 3>::Identity();
    const Eigen::Vector2d two_rhs(0, 0);
    EXPECT_EQ(qp.solve(s.f, two_eq, two_rhs, s.C, s.d, QpOptions{}, result),
              QpStatus::BadInput);  // ne > MaxEq
    const Eigen::Matrix3d three_ineq = Eigen::Matrix3d::Identity();
    const Eigen::Vector3d three_rhs(1, 1, 1);
    EXPECT_EQ(qp.solve(s.f, s.A, s.b, three_ineq, three_rhs, QpOptions{}, result),
              QpStatus::BadInput);  // ni > MaxIneq
    EXPECT_EQ(qp.solve(Eigen::Vector2d(1, 1), s.A, s.b, s.C, s.d, QpOptions{}, result),
              QpStatus::BadInput);  // f of wrong size
    EXPECT_EQ(qp.solve(s.f, s.A, s.b, s.C, Eigen::Vector3d(1, 1, 1), QpOptions{}, result),
              QpStatus::BadInput);  // d does not match C
    EXPECT_EQ(
        qp.solve(s.f, s.A, s.b, Eigen::Matrix<double, 2, 2>::Identity(), s.d, QpOptions{}, result),
        QpStatus::BadInput);  // C with wrong column count
    QpOptions negative_budget;
    negative_budget.max_iterations = -1;
    EXPECT_EQ(qp.solve(s.f, s.A, s.b, s.C, s.d, negative_budget, result), QpStatus::BadInput);
    DenseQp<3, 1, 2>::ActiveSet out_of_range;
    out_of_range.push(2);
    EXPECT_EQ(qp.solve(s.f, s.A, s.b, s.C, s.d, QpOptions{}, result, &out_of_range),
              QpStatus::BadInput);
    // Zero-row constraint matrices may have any column count.
    EXPECT_EQ(
        qp.solve(s.f, Eigen::Matrix<double, 0, 0>(), Eigen::Matrix<double, 0, 1>(),
                 Eigen::Matrix<double, 0, 5>(), Eigen::Matrix<double, 0, 1>(), QpOptions{}, result),
        QpStatus::Optimal);
}

TEST(DenseQpBadInput, InconsistentEqualitiesButConsistentDuplicatesAreFine) {
    DenseQp<3, 4, 2> qp;
    DenseQp<3, 4, 2>::Result result;
    const SmallProblem s;
    kestrel::test::NoHeapScope no_heap("qp solve");
    ASSERT_EQ(qp.factor(s.H), QpStatus::Optimal);
    Eigen::Matrix<double, 3, 3> A;
    A << 1, 1, 1, 1, -1, 0, 2, 0, 1;  // row 3 = row 1 + row 2
    EXPECT_EQ(qp.solve(s.f, A, Eigen::Vector3d(1, 0, 1), s.C, s.d, QpOptions{}, result),
              QpStatus::Optimal);
    EXPECT_LE(result.kkt.max_relative(), kKktTolerance);
    EXPECT_EQ(qp.solve(s.f, A, Eigen::Vector3d(1, 0, 1.001), s.C, s.d, QpOptions{}, result),
              QpStatus::BadInput);
    Eigen::Matrix<double, 4, 3> repeated;
    repeated << 1, 1, 1, 1, 1, 1, 2, 2, 2, 0, 0, 1;
    EXPECT_EQ(
        qp.solve(s.f, repeated, Eigen::Vector4d(1, 1, 2, 0.25), s.C, s.d, QpOptions{}, result),
        QpStatus::Optimal);
    EXPECT_LE(result.kkt.max_relative(), kKktTolerance);
    EXPECT_EQ(
        qp.solve(s.f, repeated, Eigen::Vector4d(1, 1, 2.5, 0.25), s.C, s.d, QpOptions{}, result),
        QpStatus::BadInput);
}

TEST(DenseQpSmall, ZeroCapacitiesAndOneVariable) {
    DenseQp<1, 0, 2> qp;
    DenseQp<1, 0, 2>::Result result;
    kestrel::test::NoHeapScope no_heap("qp solve");
    ASSERT_EQ(qp.factor(Eigen::Matrix<double, 1, 1>::Constant(2.0)), QpStatus::Optimal);
    const Eigen::Matrix<double, 1, 1> f = Eigen::Matrix<double, 1, 1>::Constant(-6.0);
    const Eigen::Matrix<double, 2, 1> C(1.0, -1.0);
    const Eigen::Vector2d d(1.0, 1.0);  // -1 <= x <= 1, unconstrained optimum x = 3
    ASSERT_EQ(qp.solve(f, Eigen::Matrix<double, 0, 1>(), Eigen::Matrix<double, 0, 1>(), C, d,
                       QpOptions{}, result),
              QpStatus::Optimal);
    EXPECT_DOUBLE_EQ(result.x(0), 1.0);
    EXPECT_DOUBLE_EQ(result.ineq_multipliers(0), 4.0);  // 2x - 6 + mu = 0
    ASSERT_EQ(result.active_set.count, 1);
    EXPECT_EQ(result.active_set.indices[0], 0);
    EXPECT_DOUBLE_EQ(result.objective, 1.0 - 6.0);
}

TEST(DenseQpKkt, FreeFunctionReportsKnownResiduals) {
    const Eigen::Matrix2d H = Eigen::Matrix2d::Identity();
    const Eigen::Vector2d f(1, 0);
    const Eigen::Matrix<double, 1, 2> A(1, 1);
    const Eigen::Matrix<double, 1, 1> b = Eigen::Matrix<double, 1, 1>::Constant(1.0);
    const Eigen::Matrix<double, 1, 2> C(1, 0);
    const Eigen::Matrix<double, 1, 1> d = Eigen::Matrix<double, 1, 1>::Constant(0.0);
    const Eigen::Vector2d x(0.5, 0.25);  // A x - b = -0.25, C x - d = 0.5
    const Eigen::Matrix<double, 1, 1> lambda = Eigen::Matrix<double, 1, 1>::Constant(-0.25);
    const Eigen::Matrix<double, 1, 1> mu = Eigen::Matrix<double, 1, 1>::Constant(-1.0);
    kestrel::test::NoHeapScope no_heap("qp solve");
    const auto report = kestrel::qp::compute_kkt_report(H, f, A, b, C, d, x, lambda, mu);
    // Hx + f + A'lambda + C'mu = (0.5 + 1 - 0.25 - 1, 0.25 - 0.25) = (0.25, 0)
    EXPECT_DOUBLE_EQ(report.stationarity, 0.25);
    EXPECT_DOUBLE_EQ(report.primal_feasibility, 0.5);
    EXPECT_DOUBLE_EQ(report.complementarity, 0.5);
    EXPECT_DOUBLE_EQ(report.dual_sign, 1.0);
    // |H||x| + |f| + |A||lambda| + |C||mu| + 1 = 0.5 + 1 + 0.5 + 1 + 1
    EXPECT_DOUBLE_EQ(report.relative_stationarity, 0.25 / 4.0);
    EXPECT_DOUBLE_EQ(report.relative_primal_feasibility, 0.5 / (1.0 + 1.0 + 0.5 + 0.0 + 1.0));
    EXPECT_DOUBLE_EQ(report.relative_complementarity, 0.5 / (1.0 * 0.5 + 1.0));
    EXPECT_DOUBLE_EQ(report.relative_dual_sign, 0.5);
    EXPECT_DOUBLE_EQ(kestrel::qp::objective_value(H, f, x), 0.5 * (0.25 + 0.0625) + 0.5);
    const Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 3, 1> wrong_size_x = Eigen::Vector3d::Zero();
    const auto mismatched =
        kestrel::qp::compute_kkt_report(H, f, A, b, C, d, wrong_size_x, lambda, mu);
    EXPECT_EQ(mismatched.max_relative(), kestrel::qp::KktReport::kUnknown);
}

TEST(DenseQpStatus, NamesAreStable) {
    EXPECT_STREQ(kestrel::qp::to_string(QpStatus::Optimal), "Optimal");
    EXPECT_STREQ(kestrel::qp::to_string(QpStatus::IterationLimit), "IterationLimit");
    EXPECT_STREQ(kestrel::qp::to_string(QpStatus::Infeasible), "Infeasible");
    EXPECT_STREQ(kestrel::qp::to_string(QpStatus::BadInput), "BadInput");
}

}  // namespace
