#pragma once

// Dense strictly convex QP solver, Goldfarb-Idnani dual active-set method, no heap.
//
//   min 1/2 x'Hx + f'x   s.t.   A x = b,   C x <= d,   H symmetric positive definite.
//
// The method starts at the unconstrained minimiser -H^-1 f, adds the most violated inequality
// and drops active ones whose multiplier would turn negative, so every iterate is dual feasible
// and the first primal feasible one is optimal. It keeps J = L^-T Q and upper-triangular R with
// L^-1 N = Q [R; 0] (H = L L', N = active normals), updated by Givens rotations.
//
// H is factored once (factor) and reused by any number of solves with different f, A, b, C, d,
// e.g. the x, y and z axes of one trajectory fit. Capacities are template parameters; the actual
// sizes are run-time and are checked against them.

#include <Eigen/Dense>
#include <array>

#include "qp/kkt.hpp"
#include "qp/qp_types.hpp"

namespace kestrel::qp {

// Eigen storage with capacity fixed at compile time and a run-time size up to that capacity.
// Eigen demands row-major storage when the capacity is a single row.
template <int MaxRows, int MaxCols>
using BoundedMatrix =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic,
                  (MaxRows == 1 && MaxCols != 1) ? Eigen::RowMajor : Eigen::ColMajor, MaxRows,
                  MaxCols>;
template <int MaxRows>
using BoundedVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, MaxRows, 1>;

template <int MaxVars, int MaxEq, int MaxIneq>
class DenseQp {
    static_assert(MaxVars >= 1, "a QP needs at least one variable");
    static_assert(MaxEq >= 0 && MaxIneq >= 0, "constraint capacities cannot be negative");
    // Eigen mishandles zero-capacity vectors (setZero(0) asserts), so storage has at least one
    // slot; the run-time limits are still MaxEq and MaxIneq.
    static constexpr int kEqStorage = MaxEq > 0 ? MaxEq : 1;
    static constexpr int kIneqStorage = MaxIneq > 0 ? MaxIneq : 1;

  public:
    using Vector = BoundedVector<MaxVars>;
    using EqVector = BoundedVector<kEqStorage>;
    using IneqVector = BoundedVector<kIneqStorage>;
    using Hessian = BoundedMatrix<MaxVars, MaxVars>;
    using EqMatrix = BoundedMatrix<kEqStorage, MaxVars>;
    using IneqMatrix = BoundedMatrix<kIneqStorage, MaxVars>;

    // Indices (0-based rows of C) of inequalities treated as active.
    struct ActiveSet {
        std::array<int, MaxIneq> indices{};
        int count = 0;

        // False (set unchanged) when full.
        bool push(int inequality_index) {
            if (count >= MaxIneq) return false;
            indices[static_cast<std::size_t>(count++)] = inequality_index;
            return true;
        }
        void clear() { count = 0; }
    };

    struct Result {
        QpStatus status = QpStatus::BadInput;
        // True when x satisfies every constraint (within QpOptions::acceptance_tolerance).
        // At the iteration cap x is the iterate if that is feasible, else the farthest point
        // from feasible_fallback towards the iterate that stays feasible; without either,
        // false. False also for Infeasible and BadInput. When false, x is zero: do not use it.
        bool has_feasible_point = false;
        int iterations = 0;  // Main-loop dual steps taken (see QpOptions::max_iterations).
        Vector x;
        // Multipliers of the final dual iterate (at the cap they need not match x):
        EqVector eq_multipliers;      // lambda, one per row of A (0 for a skipped dependent row).
        IneqVector ineq_multipliers;  // mu >= 0, one per row of C.
        // Inequalities active at the returned dual iterate: pass as warm start to the next solve.
        ActiveSet active_set;
        double objective = 0.0;  // 1/2 x'Hx + f'x of the returned x.
        KktReport kkt;           // Residuals of the returned x and multipliers.
    };

    // Factors H (Cholesky) for any number of later solves; returns Optimal on success. BadInput
    // when H is not square, larger than MaxVars, not finite, not symmetric (1e-10 |H|), or not
    // positive definite (a pivot below 1e-13 |H|); the solver is then unfactored and later
    // solves return BadInput.
    template <typename DerivedH>
    QpStatus factor(const Eigen::MatrixBase<DerivedH>& hessian);

    bool is_factored() const { return factored_; }
    int num_vars() const { return num_vars_; }

    // Solves with the factored H. A is ne x nv, C is ni x nv (either may have zero rows, then
    // any column count); f, b, d are column vectors; any Eigen dense type, copied into internal
    // storage. warm_start: inequalities believed active (a wrong guess only costs iterations;
    // an index outside [0, ni) is BadInput). feasible_fallback: a point known to satisfy all
    // constraints, used only if the iteration cap is hit (see Result). Returns result.status.
    template <typename DF, typename DA, typename DB, typename DC, typename DD>
    QpStatus solve(const Eigen::MatrixBase<DF>& linear, const Eigen::MatrixBase<DA>& eq_matrix,
                   const Eigen::MatrixBase<DB>& eq_rhs, const Eigen::MatrixBase<DC>& ineq_matrix,
                   const Eigen::MatrixBase<DD>& ineq_rhs, const QpOptions& options, Result& result,
                   const ActiveSet* warm_start = nullptr,
                   const Vector* feasible_fallback = nullptr);

  private:
    static constexpr int kMaxConstraints = kEqStorage + kIneqStorage;
    using ConstraintVector = BoundedVector<kMaxConstraints>;

    template <typename DF, typename DA, typename DB, typename DC, typename DD>
    bool load_problem(const Eigen::MatrixBase<DF>& linear, const Eigen::MatrixBase<DA>& eq_matrix,
                      const Eigen::MatrixBase<DB>& eq_rhs, const Eigen::MatrixBase<DC>& ineq_matrix,
                      const Eigen::MatrixBase<DD>& ineq_rhs);
    QpStatus run(const QpOptions& options, Result& result, const ActiveSet* warm_start,
                 const Vector* feasible_fallback);

    // Active-set factorization.
    void project_normal(int id);
    bool projection_is_dependent(double tolerance) const;
    void add_active(int id, double multiplier);
    void drop_active(int position);
    void seed_active(int id, double dependence_tolerance);
    void compute_point_on_active_set();

    // Dual active-set step pieces.
    void solve_dual_direction();
    void compute_primal_direction();
    int find_blocking_constraint(double& max_step) const;
    void take_dual_step(double step);

    // Constraint evaluation; every constraint is stored as n.x >= beta.
    bool is_equality(int id) const { return id < num_eq_; }
    double slack(int id, const Vector& point, double& scale) const;
    int most_violated_inequality(double tolerance) const;
    int most_negative_multiplier() const;
    bool point_is_feasible(const Vector& point, double tolerance) const;
    double largest_feasible_fraction(const Vector& from, const Vector& to) const;

    // Result assembly.
    QpStatus finish(QpStatus status, bool point_is_usable, const Vector& point, int iterations,
                    Result& result);
    QpStatus finish_at_cap(const QpOptions& options, const Vector* feasible_fallback,
                           int iterations, Result& result);
    QpStatus finish_bad_input(Result& result);

    // Set by factor().
    bool factored_ = false;
    int num_vars_ = 0;
    Hessian hessian_;
    Hessian inv_chol_t_;  // L^-T, the J of an empty active set.

    // Problem data of the current solve; column id holds n_id with n_id.x >= beta_id:
    // ids [0, ne) are equalities (n = -a_j, beta = -b_j), ids [ne, ne+ni) inequalities
    // (n = -c_i, beta = -d_i). With this sign choice all multipliers equal lambda and mu.
    int num_eq_ = 0;
    int num_ineq_ = 0;
    Vector linear_;
    BoundedMatrix<MaxVars, kMaxConstraints> normals_;
    ConstraintVector bounds_;
    ConstraintVector normal_norms_;

    // Active set: ids in order of addition (equalities first), multipliers, and J, R.
    int num_active_ = 0;
    std::array<int, MaxVars> active_ids_{};
    std::array<bool, kMaxConstraints> is_active_{};
    Vector multipliers_;
    Hessian j_;
    Hessian r_;

    // Iterate and scratch vectors.
    Vector x_;
    Vector projection_;      // J' n for the constraint being added
    Vector primal_step_;     // z = J2 J2' n
    Vector dual_direction_;  // R^-1 J1' n
    Vector work_;
    Vector blended_;
};

}  // namespace kestrel::qp

#include "qp/dense_qp_impl.hpp"
