// The spatial-temporal back-end (Fast-Tracker Sect. IV-C): from a corridor of overlapping cubes
// and start / end states to a validated minimum-jerk-like trajectory, or a failure status.
//
//   1. one piece per cube; two initial guesses (taut string through the overlaps, Hermite curve
//      between the boundary states), and a third along the front end's timed path when the
//      caller gives one, each at its best duration scale, the cheapest kept (the start decides
//      the answer under a fixed budget: the geometric guesses know nothing of the timing an end
//      velocity needs, and from them a runner-chasing plan was seen to turn back on itself);
//   2. L-BFGS on J_S + J_F + J_D (spatial_temporal_cost.hpp), a fixed budget per round;
//   3. validate (trajectory_validator.hpp) against the caller's whole corridor; if rejected,
//      split pieces that leave their cube or break v_max / a_max and re-optimize from the
//      current answer, at most split_rounds times (once for a v_max / a_max failure when a
//      recovery attempt is left: splitting was measured to rarely mend those);
//   4. still rejected: up to recovery_attempts fresh runs of 1-3 on the corridor without the
//      cubes the start (end) has already passed into the next (previous) one of (a piece held
//      in such a cube only forces needless braking) and with the speed and acceleration
//      penalties multiplied by recovery_penalty_gain per attempt.
//   All of it within max_call_evaluations cost evaluations (plus the initial guesses' few):
//   when they are spent, the current answer is validated and no further round or attempt runs.
//   Only a validated trajectory is written to `out`.
//
// The end state is the caller's: for tracking, the front-end path's end position and velocity
// (the vehicle keeps moving with the target); for re-locating, rest or the predicted target
// velocity. All memory is in the caller-owned workspace.
#pragma once

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

#include "backend/backend_config.hpp"
#include "backend/backend_status.hpp"
#include "backend/corridor_problem.hpp"
#include "backend/minimum_jerk.hpp"
#include "backend/spatial_temporal_cost.hpp"
#include "backend/trajectory_validator.hpp"
#include "base/static_vector.hpp"
#include "corridor/path_curve.hpp"
#include "map/occupancy_query.hpp"
#include "optim/lbfgs.hpp"
#include "traj/piecewise_trajectory.hpp"

namespace kestrel::backend {

// Decision variables for M pieces: 3 (M - 1) waypoint coordinates and M time variables.
constexpr std::size_t decision_dimension(std::size_t pieces) {
    return pieces == 0 ? 0 : 4 * pieces - 3;
}

template <std::size_t MaxPieces, std::size_t MaxDim, std::size_t History>
class TrajectoryOptimizer {
    static_assert(MaxPieces >= 1, "need at least one piece");
    static_assert(MaxDim >= decision_dimension(MaxPieces),
                  "the L-BFGS dimension must hold 4 * pieces - 3 variables");

  public:
    using Lbfgs = optim::LbfgsWorkspace<MaxDim, History>;
    using Vector = typename Lbfgs::Vector;
    using Trajectory = traj::PiecewiseTrajectory<MaxPieces>;

    TrajectoryOptimizer() : solver_(jerk_storage_.buffers()) {}
    TrajectoryOptimizer(const TrajectoryOptimizer&) = delete;
    TrajectoryOptimizer& operator=(const TrajectoryOptimizer&) = delete;

    // The last optimized candidate, validated or not (for diagnostics and tests; flown only
    // through `out`, which optimize fills only when it returns kValidated).
    traj::TrajectoryView candidate() const {
        return traj::TrajectoryView(pieces_.data(), candidate_pieces_);
    }

    // `out` is cleared, and filled only when the result is kValidated. `timed_path`, when given
    // (and config.path_guess), runs from `start` to `end` in the time the front end gave it.
    BackendResult optimize(const BackendConfig& config, const map::OccupancyQuery& map,
                           const IVector<Eigen::AlignedBox3d>& corridor,
                           const traj::KinematicState& start, const traj::KinematicState& end,
                           Trajectory& out, const corridor::PathCurve* timed_path = nullptr) {
        out.clear();
        const corridor::PathCurve* path_guess = config.path_guess ? timed_path : nullptr;
        candidate_pieces_ = 0;
        BackendResult result;
        result.bad_input = check_inputs(config, corridor, start, end, MaxPieces);
        if (result.bad_input != BadInput::kNone) {
            result.status = BackendStatus::kBadInput;
            return result;
        }
        PieceLayout layout{boxes_.data(), waypoints_.data(), durations_.data(), flags_.data(),
                           MaxPieces};
        ValidationReport report;
        for (int attempt = 0;; ++attempt) {
            // Recovery attempts drop the cubes the start / end have already passed and stiffen
            // the limit penalties; the first attempt is left as it was measured to work best.
            const double gain = std::pow(config.recovery_penalty_gain, attempt);
            if (attempt == 1) {
                result.trimmed_cubes =
                    static_cast<int>(trim_corridor(corridor, start, end, trimmed_));
            }
            const IVector<Eigen::AlignedBox3d>& cubes = attempt == 0 ? corridor : trimmed_;
            const bool recovery_left = attempt < config.recovery_attempts;
            if (!run_attempt(config, gain, map, cubes, corridor, start, end, path_guess,
                             recovery_left, layout, result, report)) {
                result.status = BackendStatus::kSolveFailed;
                return result;
            }
            if (report.ok() || attempt >= config.recovery_attempts ||
                !is_recoverable(report.failure)) {
                break;
            }
            if (result.evaluations + kInitialGuessMaxEvaluations >= config.max_call_evaluations) {
                result.budget_exhausted = true;  // the call's budget is spent: no recovery
                break;
            }
            ++result.recovery_attempts;
        }

        const traj::TrajectoryView view(pieces_.data(), layout.pieces);
        result.pieces = static_cast<int>(layout.pieces);
        result.duration_s = view.duration();
        result.max_speed = report.max_speed;
        result.max_accel = report.max_accel;
        result.failure = report.failure;
        if (!report.ok()) {
            result.status = BackendStatus::kValidationFailed;
            return result;
        }
        for (std::size_t i = 0; i < layout.pieces; ++i) {
            if (!out.push_back(pieces_[i].coeffs, pieces_[i].duration)) {
                out.clear();
                result.status = BackendStatus::kSolveFailed;
                return result;
            }
        }
        result.status = BackendStatus::kValidated;
        return result;
    }

    // Duration-scale steps of scale_initial_durations(), and so the cost evaluations of
    // choose_initial_guess() at most: three guesses, each scanned from scale 1 up, or one step
    // up and then down.
    static constexpr int kMaxScaleUp = 10;
    static constexpr int kMaxScaleDown = 4;
    static constexpr int kInitialGuesses = 3;
    static constexpr int kInitialGuessMaxEvaluations =
        kInitialGuesses * (1 + (kMaxScaleUp > 1 + kMaxScaleDown ? kMaxScaleUp : 1 + kMaxScaleDown));

  private:
    static bool is_limit_failure(ValidationFailure failure) {
        return failure == ValidationFailure::kVelocity ||
               failure == ValidationFailure::kAcceleration;
    }
    // Failures another attempt may fix (not the sample budget, which depends on the duration
    // the time weight chooses).
    static bool is_recoverable(ValidationFailure failure) {
        return is_limit_failure(failure) || failure == ValidationFailure::kCorridor ||
               failure == ValidationFailure::kCollision;
    }

    // One attempt from a fresh initial guess with a piece per cube of `cubes`: L-BFGS, validate
    // against the caller's whole `corridor`, split and re-optimize for at most split_rounds
    // rounds. The speed and acceleration penalties are scaled by `penalty_gain`; `path_guess`
    // (may be null) is the front end's timed path for the third initial guess. False when the
    // solve breaks down numerically.
    bool run_attempt(const BackendConfig& config, double penalty_gain,
                     const map::OccupancyQuery& map, const IVector<Eigen::AlignedBox3d>& cubes,
                     const IVector<Eigen::AlignedBox3d>& corridor,
                     const traj::KinematicState& start, const traj::KinematicState& end,
                     const corridor::PathCurve* path_guess, bool recovery_left, PieceLayout& layout,
                     BackendResult& result, ValidationReport& report) {
        CostWeights weights;
        weights.time = config.time_weight;
        weights.barrier = config.barrier_weight;
        weights.penalty.speed = penalty_gain * config.speed_penalty_weight;
        weights.penalty.accel = penalty_gain * config.accel_penalty_weight;
        weights.penalty.corridor = config.corridor_penalty_weight;
        weights.penalty.speed_limit = config.penalty_limit_scale * config.max_speed;
        weights.penalty.accel_limit = config.penalty_limit_scale * config.max_accel;
        weights.penalty.corridor_margin = config.corridor_margin_m;
        weights.penalty.samples_per_piece = config.samples_per_piece;
        SpatialTemporalCost cost(solver_,
                                 CostBuffers{eval_waypoints_.data(), eval_durations_.data(),
                                             grad_waypoints_.data(), grad_durations_.data()},
                                 weights);
        optim::LbfgsConfig lbfgs_config = config.lbfgs();
        auto objective = [&cost](const Vector& x, Vector& gradient) {
            gradient.resize(x.size());
            return cost.evaluate(x.data(), gradient.data());
        };

        choose_initial_guess(config, cubes, start, end, path_guess, cost, layout,
                             result.evaluations);
        for (int round = 0;; ++round) {
            // The call's evaluation budget bounds all rounds and attempts together; the first
            // round always runs (at least one evaluation), so there is a candidate to validate.
            const int remaining = config.max_call_evaluations - result.evaluations;
            if (round > 0 && remaining < 1) {
                result.budget_exhausted = true;
                break;
            }
            lbfgs_config.max_evaluations = std::max(1, std::min(config.max_evaluations, remaining));
            cost.set_problem(start, end, boxes_.data(), layout.pieces);
            x_.resize(static_cast<Eigen::Index>(cost.dimension()));
            cost.pack(waypoints_.data(), durations_.data(), x_.data());
            const optim::LbfgsResult run =
                optim::lbfgs_minimize<MaxDim, History>(objective, x_, lbfgs_config, lbfgs_);
            ++result.optimizer_runs;
            result.iterations += run.iterations;
            result.evaluations += run.evaluations;
            if (run.status == optim::LbfgsStatus::kBudgetExhausted) result.budget_exhausted = true;
            if (run.status == optim::LbfgsStatus::kNotFiniteStart ||
                run.status == optim::LbfgsStatus::kInvalidArgument) {
                return false;
            }
            result.cost = run.cost;
            cost.unpack(x_.data(), waypoints_.data(), durations_.data());
            if (!build_pieces(start, end, layout.pieces)) return false;
            const traj::TrajectoryView view(pieces_.data(), layout.pieces);
            report = validate_trajectory(view, corridor, map, start, end, config);
            result.samples_checked += report.samples;
            // Split only what validation rejects: a piece may leave its own cube inside the
            // corridor union, and re-optimizing a valid answer was measured to spoil some.
            if (report.ok() || round >= config.split_rounds) break;
            // Splitting rarely mends a limit failure; a recovery attempt usually does.
            if (recovery_left && round >= 1 && is_limit_failure(report.failure)) break;
            if (mark_pieces_to_split(view, config, layout, result.samples_checked) == 0) break;
            if (split_marked_pieces(view, layout) == 0) break;  // out of capacity
            ++result.split_rounds;
        }
        return true;
    }

    // Under a fixed budget the start decides the answer: of the initial durations times
    // 2^(k/2), k = -4..4, keep those of least cost (one evaluation each).
    // The initial guesses (taut string, Hermite curve, `path_guess` when not null), each at its
    // best duration scale; the one of least cost is left in `layout`.
    void choose_initial_guess(const BackendConfig& config,
                              const IVector<Eigen::AlignedBox3d>& corridor,
                              const traj::KinematicState& start, const traj::KinematicState& end,
                              const corridor::PathCurve* path_guess, SpatialTemporalCost& cost,
                              PieceLayout& layout, int& evaluations) {
        initial_guess(config, corridor, start, end, layout);
        cost.set_problem(start, end, boxes_.data(), layout.pieces);
        double best_cost = scale_initial_durations(cost, layout, evaluations);
        keep_guess(layout);
        hermite_initial_guess(config, corridor, start, end, layout);
        const double hermite_cost = scale_initial_durations(cost, layout, evaluations);
        if (hermite_cost <= best_cost) {
            if (path_guess == nullptr) return;
            best_cost = hermite_cost;
            keep_guess(layout);
        }
        if (path_guess != nullptr) {
            path_initial_guess(corridor, *path_guess, layout);
            if (scale_initial_durations(cost, layout, evaluations) < best_cost) return;
        }
        restore_guess(layout);
    }
    // The best guess so far, while another is tried in `layout`.
    void keep_guess(const PieceLayout& layout) {
        for (std::size_t i = 0; i < layout.pieces; ++i) {
            saved_waypoints_[i] = layout.waypoints[i];
            saved_durations_[i] = layout.durations[i];
        }
    }
    void restore_guess(PieceLayout& layout) const {
        for (std::size_t i = 0; i < layout.pieces; ++i) {
            layout.waypoints[i] = saved_waypoints_[i];
            layout.durations[i] = saved_durations_[i];
        }
    }

    // Multiplies the durations by the power of sqrt(2) of least cost, walking from 1 up (at
    // most kMaxScaleUp steps) or else down (kMaxScaleDown) while the cost falls; returns that
    // cost.
    double scale_initial_durations(SpatialTemporalCost& cost, PieceLayout& layout,
                                   int& evaluations) {
        const std::size_t m = layout.pieces;
        for (std::size_t i = 0; i < m; ++i) base_durations_[i] = layout.durations[i];
        x_.resize(static_cast<Eigen::Index>(cost.dimension()));
        scan_gradient_.resize(x_.size());
        const auto cost_at = [&](int k) {
            const double scale = std::pow(2.0, 0.5 * k);
            for (std::size_t i = 0; i < m; ++i) layout.durations[i] = scale * base_durations_[i];
            cost.pack(layout.waypoints, layout.durations, x_.data());
            ++evaluations;
            const double value = cost.evaluate(x_.data(), scan_gradient_.data());
            return std::isnan(value) ? std::numeric_limits<double>::infinity() : value;
        };
        int best_k = 0;
        double best_cost = cost_at(0);
        for (int direction : {1, -1}) {
            const int steps = direction > 0 ? kMaxScaleUp : kMaxScaleDown;
            for (int k = direction; std::abs(k) <= steps; k += direction) {
                const double value = cost_at(k);
                if (!(value < best_cost)) break;
                best_cost = value;
                best_k = k;
            }
            if (best_k != 0) break;
        }
        const double scale = std::pow(2.0, 0.5 * best_k);
        for (std::size_t i = 0; i < m; ++i) layout.durations[i] = scale * base_durations_[i];
        return best_cost;
    }

    bool build_pieces(const traj::KinematicState& start, const traj::KinematicState& end,
                      std::size_t pieces) {
        if (!solver_.solve(start, end, waypoints_.data(), durations_.data(), pieces)) return false;
        for (std::size_t i = 0; i < pieces; ++i) pieces_[i] = solver_.piece(i);
        candidate_pieces_ = pieces;
        return true;
    }

    MinimumJerkStorage<MaxPieces> jerk_storage_;
    MinimumJerk solver_;
    Lbfgs lbfgs_;
    Vector x_;
    StaticVector<Eigen::AlignedBox3d, MaxPieces> trimmed_;
    std::array<Eigen::AlignedBox3d, MaxPieces> boxes_{};
    std::array<Eigen::Vector3d, MaxPieces> waypoints_{};
    std::array<double, MaxPieces> durations_{};
    std::array<double, MaxPieces> base_durations_{};
    std::array<Eigen::Vector3d, MaxPieces> saved_waypoints_{};
    std::array<double, MaxPieces> saved_durations_{};
    Vector scan_gradient_;
    std::array<bool, MaxPieces> flags_{};
    std::array<Eigen::Vector3d, MaxPieces> eval_waypoints_{};
    std::array<double, MaxPieces> eval_durations_{};
    std::array<Eigen::Vector3d, MaxPieces> grad_waypoints_{};
    std::array<double, MaxPieces> grad_durations_{};
    std::array<traj::PolynomialPiece, MaxPieces> pieces_{};
    std::size_t candidate_pieces_ = 0;
};

}  // namespace kestrel::backend
