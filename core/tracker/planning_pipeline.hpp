// The planning stages of one cycle, owned in one place with all their memory:
//   tracking:    kinodynamic search towards the stand-off future -> corridor -> back-end;
//   re-locating: grid path to where the target was last seen, joined with the repaired
//                predicted path after it -> corridor -> back-end (ending at rest or at the
//                predicted target velocity);
//   guided:      grid path (on a coarse grid of whole free cells) to the stand-off point, its
//                first look-ahead -> corridor -> back-end, to rest (the way out of a pocket
//                the hybrid A*'s horizon cannot see past).
// Every stage has its own work budget; the back-end validates before anything is returned.
// Stage times are read from an optional stopwatch clock for reports only.
#pragma once

#include <algorithm>

#include "backend/trajectory_optimizer.hpp"
#include "base/static_vector.hpp"
#include "corridor/corridor.hpp"
#include "corridor/polyline_path.hpp"
#include "hal/clock.hpp"
#include "search/grid_astar.hpp"
#include "search/kinodynamic_search.hpp"
#include "search/path_repair.hpp"
#include "tracker/plan_checks.hpp"
#include "tracker/target_goals.hpp"
#include "tracker/tracker_config.hpp"
#include "tracker/tracker_types.hpp"

namespace kestrel::tracker {

template <typename Caps>
class PlanningPipeline {
  public:
    using Trajectory = traj::PiecewiseTrajectory<Caps::kTrajectoryPieces>;

    using Optimizer = backend::TrajectoryOptimizer<Caps::kTrajectoryPieces, Caps::kLbfgsDimension,
                                                   Caps::kLbfgsHistory>;

    PlanningPipeline() = default;
    PlanningPipeline(const PlanningPipeline&) = delete;
    PlanningPipeline& operator=(const PlanningPipeline&) = delete;

    Status configure(const TrackerConfig& config) {
        if (search_.configure(config.search) != Status::kOk) return Status::kInvalidArgument;
        if (grid_.configure(config.grid) != Status::kOk) return Status::kInvalidArgument;
        config_ = &config;
        return Status::kOk;
    }
    void set_stopwatch(const hal::Clock* stopwatch) { stopwatch_ = stopwatch; }

    // One planning cycle's work budget, shared by every plan the cycle tries (the stand-off
    // plan and the retreat plan after it, a re-location after a failed tracking plan): the
    // hybrid A*'s expansions, the grid A*'s (with the repair's bridges) and the back-end's
    // evaluations. So a cycle's worst case is one of each, whatever it tries.
    void begin_cycle() {
        search_left_ = static_cast<std::uint32_t>(config_->search.max_expansions);
        grid_left_ = static_cast<std::uint32_t>(config_->grid.max_expansions);
        evaluations_left_ = config_->backend.max_call_evaluations;
    }
    std::uint32_t search_expansions_left() const { return search_left_; }
    int backend_evaluations_left() const { return evaluations_left_; }
    // Enough left for another tracking plan: a search and a back-end run worth the name.
    bool tracking_budget_left() const {
        return search_left_ > 0 && evaluations_left_ > 2 * Optimizer::kInitialGuessMaxEvaluations;
    }

    PlanOutcome plan_tracking(const map::OccupancyQuery& map, const traj::KinematicState& start,
                              const search::TargetFuture& goal, Trajectory& out,
                              CycleStatus& status) {
        const Timestamp t0 = now();
        search_.plan(map, search::KinoState{start.p, start.v}, goal, result_, search_left_);
        search_left_ -= std::min(search_left_, result_.counters.expansions);
        status.search = result_.status;
        status.expansions = result_.counters.expansions;
        if (result_.status == search::SearchStatus::kStartOccupied ||
            result_.status == search::SearchStatus::kInvalidInput ||
            result_.path.segments.empty()) {
            status.front_us += (now() - t0).us();
            return PlanOutcome::kSearchFailed;
        }
        const PlanOutcome corridor = build_corridor(map, result_.path, status);
        status.front_us += (now() - t0).us();
        if (corridor != PlanOutcome::kCommitted) return corridor;
        traj::KinematicState end;
        end.p = result_.end_state.position;
        end.v = result_.end_state.velocity;
        return optimize(map, start, end, out, status, &result_.path);
    }

    // Only a grid path that reaches `goal` guides: a partial one ends at the expanded cell
    // nearest the goal, which is where a pocket traps the vehicle. The path's first
    // `lookahead_m` is flown, to rest at its end (the next cycles plan again from further on).
    // `detour` is then the whole path's length over the straight distance (else 1).
    PlanOutcome plan_guided(const map::OccupancyQuery& map, const traj::KinematicState& start,
                            const Eigen::Vector3d& goal, double lookahead_m, Trajectory& out,
                            CycleStatus& status, double& detour) {
        const Timestamp t0 = now();
        detour = 1.0;
        const CoarseClearanceMap coarse(map);
        const search::GridCounters counters =
            find_grid_path(coarse, start.p, goal,
                           static_cast<std::uint32_t>(config_->guide_max_expansions), status);
        if (status.grid != search::GridStatus::kReached || points_.size() < 2) {
            status.front_us += (now() - t0).us();
            return PlanOutcome::kSearchFailed;
        }
        detour = counters.length_m / std::max((goal - start.p).norm(), map.resolution());
        truncate_path(lookahead_m);
        const PlanOutcome corridor =
            build_corridor(map, corridor::PolylinePath(points_, config_->relocate_speed), status);
        status.front_us += (now() - t0).us();
        if (corridor != PlanOutcome::kCommitted) return corridor;
        traj::KinematicState end;
        end.p = points_[points_.size() - 1];
        return optimize(map, start, end, out, status);
    }

    // `predicted` may be null (no prediction left): then only the grid path is flown.
    PlanOutcome plan_relocating(const map::OccupancyQuery& map, const traj::KinematicState& start,
                                const Eigen::Vector3d& goal, const corridor::PathCurve* predicted,
                                const Eigen::Vector3d& end_velocity, Trajectory& out,
                                CycleStatus& status) {
        const Timestamp t0 = now();
        (void)find_grid_path(map, start.p, goal, grid_left_, status);
        if (points_.size() < 2 || status.grid == search::GridStatus::kStartOccupied ||
            status.grid == search::GridStatus::kInvalidInput) {
            status.front_us += (now() - t0).us();
            return PlanOutcome::kSearchFailed;
        }
        bool joined = false;
        const std::size_t grid_points = points_.size();
        if (predicted != nullptr && status.grid == search::GridStatus::kReached) {
            // The bridges share what the grid search left of the cycle's grid budget.
            search::RepairCounters repair;
            const search::RepairStatus r = search::repair_path(map, *predicted, grid_, scratch_,
                                                               repaired_, repair, grid_left_);
            grid_left_ -= std::min(grid_left_, repair.grid_expansions);
            if (r == search::RepairStatus::kClear || r == search::RepairStatus::kRepaired ||
                r == search::RepairStatus::kPartial) {
                joined = append_points(repaired_);
            }
        }
        const corridor::PolylinePath path(points_, config_->relocate_speed);
        PlanOutcome corridor = build_corridor(map, path, status);
        if (corridor != PlanOutcome::kCommitted && joined) {
            // The join may cut a corner the grid path avoided: fall back to the grid path (the
            // front of points_; searching it again would find the same one).
            while (points_.size() > grid_points) points_.pop_back();
            corridor = build_corridor(map, corridor::PolylinePath(points_, config_->relocate_speed),
                                      status);
        }
        status.front_us += (now() - t0).us();
        if (corridor != PlanOutcome::kCommitted) return corridor;
        traj::KinematicState end;
        end.p = points_[points_.size() - 1];
        end.v = end_velocity;
        return optimize(map, start, end, out, status);
    }

    const search::SearchResult& last_search() const { return result_; }
    const IVector<Eigen::AlignedBox3d>& last_corridor() const { return corridor_.cubes; }

  private:
    Timestamp now() const { return stopwatch_ != nullptr ? stopwatch_->now() : Timestamp(); }

    PlanOutcome build_corridor(const map::OccupancyQuery& map, const corridor::PathCurve& path,
                               CycleStatus& status) {
        status.corridor = corridor_.build(map, path, config_->corridor);
        status.cubes = static_cast<std::uint32_t>(corridor_.cubes.size());
        return status.corridor == corridor::CorridorStatus::kOk ? PlanOutcome::kCommitted
                                                                : PlanOutcome::kCorridorFailed;
    }

    PlanOutcome optimize(const map::OccupancyQuery& map, const traj::KinematicState& start,
                         const traj::KinematicState& end, Trajectory& out, CycleStatus& status,
                         const corridor::PathCurve* timed_path = nullptr) {
        const Timestamp t0 = now();
        backend::BackendConfig budgeted = config_->backend;
        budgeted.max_call_evaluations = evaluations_left_;
        const backend::BackendResult r =
            optimizer_.optimize(budgeted, map, corridor_.cubes, start, end, out, timed_path);
        evaluations_left_ -= std::min(evaluations_left_, r.evaluations);
        status.back_us += (now() - t0).us();
        status.backend = r.status;
        status.validation = r.failure;
        status.backend_iterations = r.iterations;
        status.pieces = r.pieces;
        return r.ok() ? PlanOutcome::kCommitted : PlanOutcome::kBackendFailed;
    }

    // The grid A* into points_ with at most `limit` of what is left of the cycle's grid budget.
    search::GridCounters find_grid_path(const map::OccupancyQuery& map, const Eigen::Vector3d& from,
                                        const Eigen::Vector3d& to, std::uint32_t limit,
                                        CycleStatus& status) {
        search::GridCounters counters;
        status.grid =
            grid_.find_path(map, from, to, points_, counters, std::min(grid_left_, limit));
        grid_left_ -= std::min(grid_left_, counters.expansions);
        status.expansions = counters.expansions;
        return counters;
    }

    // Cuts points_ at `length` along it (an interpolated last point).
    void truncate_path(double length) {
        double walked = 0.0;
        for (std::size_t i = 1; i < points_.size(); ++i) {
            const double step = (points_[i] - points_[i - 1]).norm();
            if (walked + step >= length) {
                const double f = step > 0.0 ? (length - walked) / step : 0.0;
                points_[i] = points_[i - 1] + f * (points_[i] - points_[i - 1]);
                while (points_.size() > i + 1) points_.pop_back();
                return;
            }
            walked += step;
        }
    }

    bool append_points(const IVector<Eigen::Vector3d>& more) {
        std::size_t i = 0;
        // Skip points of the predicted path that repeat the grid path's end.
        while (i < more.size() &&
               (more[i] - points_[points_.size() - 1]).norm() < 0.5 * config_->map.resolution) {
            ++i;
        }
        bool any = false;
        for (; i < more.size() && points_.size() < points_.capacity(); ++i) {
            any = points_.push_back(more[i]) || any;
        }
        return any;
    }

    const TrackerConfig* config_ = nullptr;
    const hal::Clock* stopwatch_ = nullptr;
    search::KinodynamicSearch<Caps::kSearchNodes, Caps::kOpenList> search_;
    search::GridAStar<Caps::kGridNodes> grid_;
    corridor::Corridor<Caps::kCorridorCubes> corridor_;
    Optimizer optimizer_;
    std::uint32_t search_left_ = 0;
    std::uint32_t grid_left_ = 0;
    int evaluations_left_ = 0;
    search::SearchResult result_;
    StaticVector<Eigen::Vector3d, Caps::kPathPoints> points_;
    StaticVector<Eigen::Vector3d, Caps::kPathPoints> scratch_;
    StaticVector<Eigen::Vector3d, Caps::kPathPoints> repaired_;
};

}  // namespace kestrel::tracker
