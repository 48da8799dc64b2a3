#include "backend/corridor_problem.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace kestrel::backend {

namespace {

bool box_finite(const Eigen::AlignedBox3d& b) { return b.min().allFinite() && b.max().allFinite(); }

// Strictly inside, so the log barrier of a waypoint placed there is finite.
Eigen::Vector3d clamp_inside(const Eigen::Vector3d& p, const Eigen::AlignedBox3d& box) {
    const Eigen::Vector3d margin = (0.1 * box.sizes()).cwiseMin(Eigen::Vector3d::Constant(0.05));
    return p.cwiseMax(box.min() + margin).cwiseMin(box.max() - margin);
}

// Gauss-Seidel sweeps of the initial guess's taut string.
constexpr int kTautStringSweeps = 8;
// Samples of the curve an initial guess follows (Hermite or the front end's path).
constexpr int kCurveSamples = 64;
// Smallest duration the initial guess gives a piece (a zero-length piece still needs time).
constexpr double kMinInitialDuration = 0.05;

// Durations of the pieces through layout's waypoints: length / speed, the speed going linearly
// from |v_start| to |v_end| along the length and never below initial_speed_fraction * v_max.
void durations_from_speed_profile(const BackendConfig& config, const traj::KinematicState& start,
                                  const traj::KinematicState& end, PieceLayout& layout) {
    const std::size_t m = layout.pieces;
    const auto from = [&](std::size_t i) -> const Eigen::Vector3d& {
        return i == 0 ? start.p : layout.waypoints[i - 1];
    };
    const auto to = [&](std::size_t i) -> const Eigen::Vector3d& {
        return i + 1 == m ? end.p : layout.waypoints[i];
    };
    double length = 0.0;
    for (std::size_t i = 0; i < m; ++i) length += (to(i) - from(i)).norm();
    const double floor_speed = config.initial_speed_fraction * config.max_speed;
    const double v0 = std::min(start.v.norm(), config.max_speed);
    const double v1 = std::min(end.v.norm(), config.max_speed);
    double travelled = 0.0;
    for (std::size_t i = 0; i < m; ++i) {
        const double piece_length = (to(i) - from(i)).norm();
        const double share = length > 0.0 ? (travelled + 0.5 * piece_length) / length : 0.5;
        const double speed = std::max(floor_speed, v0 + share * (v1 - v0));
        layout.durations[i] = std::max(kMinInitialDuration, piece_length / speed);
        travelled += piece_length;
    }
}

}  // namespace

std::size_t trim_corridor(const IVector<Eigen::AlignedBox3d>& corridor,
                          const traj::KinematicState& start, const traj::KinematicState& end,
                          IVector<Eigen::AlignedBox3d>& out) {
    out.clear();
    if (corridor.empty()) return 0;
    std::size_t first = 0;
    std::size_t last = corridor.size() - 1;
    while (first < last && corridor[first + 1].contains(start.p)) ++first;
    while (last > first && corridor[last - 1].contains(end.p)) --last;
    for (std::size_t i = first; i <= last; ++i) (void)out.push_back(corridor[i]);
    return corridor.size() - out.size();
}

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
    // Pull the waypoints towards a taut string through the overlaps: sweeps of "midpoint of
    // the neighbours, kept strictly inside the overlap" (fewer needless turns to start from).
    for (int sweep = 0; sweep < kTautStringSweeps; ++sweep) {
        for (std::size_t i = 0; i + 1 < m; ++i) {
            const Eigen::Vector3d& before = i == 0 ? start.p : layout.waypoints[i - 1];
            const Eigen::Vector3d& after = i + 2 == m ? end.p : layout.waypoints[i + 1];
            layout.waypoints[i] =
                clamp_inside(0.5 * (before + after), corridor[i].intersection(corridor[i + 1]));
        }
    }
    durations_from_speed_profile(config, start, end, layout);
}

namespace {

// One piece per cube; each waypoint where the timed curve c(u), u in [0, 1] over `total`
// seconds, passes its overlap (the middle of the run of samples nearest it, searching forward
// from the previous waypoint's sample), each duration the curve's time between them.
template <typename Curve>
void guess_along_curve(const IVector<Eigen::AlignedBox3d>& corridor, const Curve& curve,
                       double total, PieceLayout& layout) {
    const std::size_t m = corridor.size();
    layout.pieces = m;
    for (std::size_t i = 0; i < m; ++i) layout.boxes[i] = corridor[i];
    double previous_s = 0.0;
    int first = 0;
    for (std::size_t i = 0; i + 1 < m; ++i) {
        const Eigen::AlignedBox3d overlap = corridor[i].intersection(corridor[i + 1]);
        double best_distance = std::numeric_limits<double>::infinity();
        int best_first = first;
        int best_last = first;
        for (int k = first; k <= kCurveSamples; ++k) {
            const double u = static_cast<double>(k) / kCurveSamples;
            const double distance = overlap.exteriorDistance(curve(u));
            if (distance < best_distance) {
                best_distance = distance;
                best_first = k;
                best_last = k;
            } else if (distance == best_distance && best_last == k - 1) {
                best_last = k;
            }
        }
        const int k = (best_first + best_last) / 2;
        const double u = static_cast<double>(k) / kCurveSamples;
        layout.waypoints[i] = clamp_inside(curve(u), overlap);
        layout.durations[i] = std::max(kMinInitialDuration, (u - previous_s) * total);
        previous_s = u;
        first = k;
    }
    layout.durations[m - 1] = std::max(kMinInitialDuration, (1.0 - previous_s) * total);
}

}  // namespace

void hermite_initial_guess(const BackendConfig& config,
                           const IVector<Eigen::AlignedBox3d>& corridor,
                           const traj::KinematicState& start, const traj::KinematicState& end,
                           PieceLayout& layout) {
    const double speed = std::max(config.initial_speed_fraction * config.max_speed,
                                  0.5 * (start.v.norm() + end.v.norm()));
    const double total = std::max(kMinInitialDuration, (end.p - start.p).norm() / speed);
    // Cubic Hermite curve h(s), s in [0, 1], with h' = v T at the ends.
    const Eigen::Vector3d m0 = total * start.v;
    const Eigen::Vector3d m1 = total * end.v;
    const auto curve = [&](double u) {
        const double u2 = u * u;
        const double u3 = u2 * u;
        return (2.0 * u3 - 3.0 * u2 + 1.0) * start.p + (u3 - 2.0 * u2 + u) * m0 +
               (-2.0 * u3 + 3.0 * u2) * end.p + (u3 - u2) * m1;
    };
    guess_along_curve(corridor, curve, total, layout);
}

void path_initial_guess(const IVector<Eigen::AlignedBox3d>& corridor,
                        const corridor::PathCurve& path, PieceLayout& layout) {
    const double total = std::max(kMinInitialDuration, path.duration());
    guess_along_curve(
        corridor, [&](double u) { return path.position(u * path.duration()); }, total, layout);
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
