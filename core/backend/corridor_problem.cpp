#include "backend/corridor_problem.hpp"

#include <algorithm>
#include <cmath>

namespace kestrel::backend {

namespace {

bool box_finite(const Eigen::AlignedBox3d& b) { return b.min().allFinite() && b.max().allFinite(); }

// Strictly inside, so the log barrier of a waypoint placed there is finite.
Eigen::Vector3d clamp_inside(const Eigen::Vector3d& p, const Eigen::AlignedBox3d& box) {
    const Eigen::Vector3d margin = (0.1 * box.sizes()).cwiseMin(Eigen::Vector3d::Constant(0.05));
    return p.cwiseMax(box.min() + margin).cwiseMin(box.max() - margin);
}

// Smallest duration the initial guess gives a piece (a zero-length piece still needs time).
constexpr double kMinInitialDuration = 0.05;
// The initial durations are stretched at most this much towards the J_S + time optimum.
constexpr double kMaxInitialStretch = 10.0;

}  // namespace

BadInput check_inputs(const BackendConfig& config, const IVector<Eigen::AlignedBox3d>& corridor,
                      const traj::KinematicState& start, const traj::KinematicState& end,
                      std::size_t max_pieces) {
    if (config.validate() != Status::kOk) return BadInput::kInvalidConfig;
    if (!start.all_finite() || !end.all_finite()) return BadInput::kNotFinite;
    if (corridor.empty()) return BadInput::kEmptyCorridor;
    if (corridor.size() > max_pieces) return BadInput::kTooManyCubes;
    for (std::size_t i = 0; i < corridor.size(); ++i) {
        if (!box_finite(corridor[i])) return BadInput::kNotFinite;
        if (!((corridor[i].max() - corridor[i].min()).minCoeff() > 0.0)) {
            return BadInput::kInvalidCube;
        }
        if (i > 0) {
            const Eigen::AlignedBox3d overlap = corridor[i - 1].intersection(corridor[i]);
            if (!((overlap.max() - overlap.min()).minCoeff() > 0.0)) {
                return BadInput::kDisjointCubes;
            }
        }
    }
    if (!corridor.front().contains(start.p)) return BadInput::kStartOutsideCorridor;
    if (!corridor.back().contains(end.p)) return BadInput::kEndOutsideCorridor;
    return BadInput::kNone;
}

void initial_guess(const BackendConfig& config, const IVector<Eigen::AlignedBox3d>& corridor,
                   const traj::KinematicState& start, const traj::KinematicState& end,
                   PieceLayout& layout) {
    const std::size_t m = corridor.size();
    layout.pieces = m;
    for (std::size_t i = 0; i < m; ++i) layout.boxes[i] = corridor[i];
    for (std::size_t i = 0; i + 1 < m; ++i) {
        layout.waypoints[i] = corridor[i].intersection(corridor[i + 1]).center();
    }
    const double speed = config.initial_speed_fraction * config.max_speed;
    for (std::size_t i = 0; i < m; ++i) {
        const Eigen::Vector3d& from = i == 0 ? start.p : layout.waypoints[i - 1];
        const Eigen::Vector3d& to = i + 1 == m ? end.p : layout.waypoints[i];
        layout.durations[i] = std::max(kMinInitialDuration, (to - from).norm() / speed);
    }
}

void stretch_initial_durations(const BackendConfig& config, const traj::KinematicState& start,
                               const traj::KinematicState& end, MinimumJerk& solver,
                               PieceLayout& layout) {
    if (!(config.time_weight > 0.0)) return;
    if (!solver.solve(start, end, layout.waypoints, layout.durations, layout.pieces)) return;
    double total = 0.0;
    for (std::size_t i = 0; i < layout.pieces; ++i) total += layout.durations[i];
    const double energy = solver.jerk_energy();
    const double stretch = std::pow(5.0 * energy / (config.time_weight * total), 1.0 / 6.0);
    if (!std::isfinite(stretch) || stretch <= 1.0) return;
    const double alpha = std::min(stretch, kMaxInitialStretch);
    for (std::size_t i = 0; i < layout.pieces; ++i) layout.durations[i] *= alpha;
}

std::size_t mark_pieces_to_split(const traj::TrajectoryView& trajectory,
                                 const BackendConfig& config, PieceLayout& layout, int& samples) {
    std::size_t marked = 0;
    for (std::size_t i = 0; i < layout.pieces; ++i) layout.flags[i] = false;
    const double speed_bound = config.max_speed;
    const double accel_bound = config.max_accel;
    const std::size_t budget = static_cast<std::size_t>(config.max_samples);
    samples += static_cast<int>(trajectory.sample(
        config.sample_step_s, budget,
        [&](double, std::size_t piece, const traj::KinematicState& s) {
            if (layout.flags[piece]) return true;
            const bool bad = !s.all_finite() || layout.boxes[piece].exteriorDistance(s.p) > 0.0 ||
                             s.v.norm() > speed_bound || s.a.norm() > accel_bound;
            if (bad) {
                layout.flags[piece] = true;
                ++marked;
            }
            return true;
        }));
    return marked;
}

std::size_t split_marked_pieces(const traj::TrajectoryView& trajectory, PieceLayout& layout) {
    std::size_t split = 0;
    // From the back, so the indices of pieces not yet visited stay valid.
    for (std::size_t i = layout.pieces; i-- > 0;) {
        if (!layout.flags[i] || layout.pieces >= layout.max_pieces) continue;
        const traj::PolynomialPiece& piece = trajectory.piece(i);
        const double half = 0.5 * piece.duration;
        const Eigen::Vector3d middle = clamp_inside(piece.position(half), layout.boxes[i]);
        // Shift pieces i+1.. and waypoints i.. one slot back.
        for (std::size_t k = layout.pieces; k > i + 1; --k) {
            layout.boxes[k] = layout.boxes[k - 1];
            layout.durations[k] = layout.durations[k - 1];
        }
        for (std::size_t k = layout.pieces - 1; k > i; --k)
            layout.waypoints[k] = layout.waypoints[k - 1];
        layout.boxes[i + 1] = layout.boxes[i];
        layout.durations[i] = half;
        layout.durations[i + 1] = half;
        layout.waypoints[i] = middle;
        ++layout.pieces;
        ++split;
    }
    return split;
}

}  // namespace kestrel::backend
