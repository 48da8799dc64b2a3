// A piecewise-quintic 3-D trajectory with at most MaxPieces pieces, stored inside the object.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>

#include "traj/polynomial_piece.hpp"

namespace kestrel::traj {

template <std::size_t MaxPieces>
class PiecewiseTrajectory {
    static_assert(MaxPieces > 0, "a trajectory needs room for one piece");

  public:
    static constexpr std::size_t kMaxPieces = MaxPieces;

    void clear() { count_ = 0; }
    // False (and nothing added) when full, or when the duration is not finite and positive or a
    // coefficient is not finite.
    [[nodiscard]] bool push_back(const PieceCoefficients& coeffs, double duration) {
        if (count_ >= MaxPieces || !std::isfinite(duration) || !(duration > 0.0) ||
            !coeffs.allFinite()) {
            return false;
        }
        pieces_[count_].coeffs = coeffs;
        pieces_[count_].duration = duration;
        ++count_;
        return true;
    }

    // Keeps [0, t], the piece holding t shortened to end there (t after the piece's start, so
    // its new duration is positive); no-op at or past the end, empty at or before 0.
    void truncate(double t) {
        if (count_ == 0 || !(t < duration())) return;
        if (!(t > 0.0)) {
            count_ = 0;
            return;
        }
        double local = 0.0;
        const std::size_t i = view().locate(t, local);
        pieces_[i].duration = local;
        count_ = i + 1;
    }

    TrajectoryView view() const { return TrajectoryView(pieces_.data(), count_); }
    std::size_t piece_count() const { return count_; }
    bool empty() const { return count_ == 0; }
    const PolynomialPiece& piece(std::size_t i) const { return view().piece(i); }
    double duration() const { return view().duration(); }

    Eigen::Vector3d position(double t) const { return view().position(t); }
    Eigen::Vector3d velocity(double t) const { return view().velocity(t); }
    Eigen::Vector3d acceleration(double t) const { return view().acceleration(t); }
    Eigen::Vector3d jerk(double t) const { return view().jerk(t); }
    KinematicState state(double t) const { return view().state(t); }

    template <typename Visitor>
    std::size_t sample(double dt, std::size_t max_samples, Visitor&& visit) const {
        return view().sample(dt, max_samples, visit);
    }

  private:
    std::array<PolynomialPiece, MaxPieces> pieces_{};
    std::size_t count_ = 0;
};

}  // namespace kestrel::traj
