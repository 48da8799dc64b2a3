// One quintic piece of a 3-D trajectory and a non-owning view over consecutive pieces. All
// evaluation code lives here, once, for every capacity of PiecewiseTrajectory.
#pragma once

#include <Eigen/Core>
#include <cstddef>

#include "traj/kinematic_state.hpp"

namespace kestrel::traj {

inline constexpr int kPieceDegree = 5;
inline constexpr int kPieceCoefficients = kPieceDegree + 1;

// Row k holds the coefficient of t^k (local time t in [0, duration]); columns are x, y, z.
using PieceCoefficients = Eigen::Matrix<double, kPieceCoefficients, 3>;

struct PolynomialPiece {
    PieceCoefficients coeffs = PieceCoefficients::Zero();
    double duration = 0.0;

    Eigen::Vector3d position(double t) const;
    Eigen::Vector3d velocity(double t) const;
    Eigen::Vector3d acceleration(double t) const;
    Eigen::Vector3d jerk(double t) const;
    KinematicState state(double t) const;
};

// Consecutive pieces; time 0 is the start of the first piece. Times outside [0, duration()] are
// clamped, so evaluation never reads past the ends.
class TrajectoryView {
  public:
    TrajectoryView(const PolynomialPiece* pieces, std::size_t count)
        : pieces_(pieces), count_(count) {}

    std::size_t piece_count() const { return count_; }
    bool empty() const { return count_ == 0; }
    const PolynomialPiece& piece(std::size_t i) const;
    double duration() const;

    // Index of the piece holding global time t, and the local time within it.
    std::size_t locate(double t, double& local_t) const;

    Eigen::Vector3d position(double t) const;
    Eigen::Vector3d velocity(double t) const;
    Eigen::Vector3d acceleration(double t) const;
    Eigen::Vector3d jerk(double t) const;
    KinematicState state(double t) const;

    // Calls `bool visit(double t, std::size_t piece, const KinematicState&)` at t = 0, dt,
    // 2 dt, ... and once at the end time; stops when visit returns false or after max_samples
    // calls (the work budget). Returns the number of calls; 0 when dt <= 0 or the view is empty.
    template <typename Visitor>
    std::size_t sample(double dt, std::size_t max_samples, Visitor&& visit) const {
        if (count_ == 0 || !(dt > 0.0) || max_samples == 0) return 0;
        const double total = duration();
        std::size_t piece_index = 0;
        double piece_start = 0.0;
        std::size_t calls = 0;
        for (std::size_t k = 0; calls < max_samples; ++k) {
            double t = static_cast<double>(k) * dt;
            const bool last = t >= total;
            if (last) t = total;
            while (piece_index + 1 < count_ && t > piece_start + pieces_[piece_index].duration) {
                piece_start += pieces_[piece_index].duration;
                ++piece_index;
            }
            double local = t - piece_start;
            const double d = pieces_[piece_index].duration;
            local = local < 0.0 ? 0.0 : (local > d ? d : local);
            ++calls;
            if (!visit(t, piece_index, pieces_[piece_index].state(local))) break;
            if (last) break;
        }
        return calls;
    }

  private:
    const PolynomialPiece* pieces_;
    std::size_t count_;
};

}  // namespace kestrel::traj
