// The minimum-jerk piecewise quintic through given waypoints with given boundary states, and the
// exact gradient of its jerk energy with respect to the waypoints and the piece durations.
//
// For fixed waypoints q_1..q_{M-1} and durations T_1..T_M, the jerk-energy minimizer with start
// (p, v, a) and end (p, v, a) is quintic on every piece and C4 at the interior waypoints
// (Wang et al., ICRA 2021). Those conditions form one 6M x 6M banded linear system A(T) c = b(q),
// shared by x, y and z and solved in O(M). The gradient of any cost K(c, T) uses the adjoint
// G = A^-T dK/dc: dK/dq_i = G(row of q_i) and dK/dT_i = (explicit dK/dT_i) - G . (dA/dT_i c).
// Every cost term adds its dK/dc into one buffer, so one transposed solve serves them all:
//   clear_coefficient_gradient(); add_jerk_energy_partials(gT); <other terms add to
//   coefficient_gradient() and gT>; propagate_gradient(gq, gT);
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>

#include "backend/banded_lu.hpp"
#include "traj/kinematic_state.hpp"
#include "traj/polynomial_piece.hpp"

namespace kestrel::backend {

inline constexpr std::size_t kJerkBandLower = 6;
inline constexpr std::size_t kJerkBandUpper = 6;
inline constexpr std::size_t kJerkBandWidth = kJerkBandLower + kJerkBandUpper + 1;

struct MinimumJerkBuffers {
    double* band;       // 6 M_max * kJerkBandWidth
    double* coeffs;     // 6 M_max * 3
    double* adjoint;    // 6 M_max * 3
    double* durations;  // M_max
    std::size_t max_pieces;
};

template <std::size_t MaxPieces>
struct MinimumJerkStorage {
    std::array<double, 6 * MaxPieces * kJerkBandWidth> band{};
    std::array<double, 18 * MaxPieces> coeffs{};
    std::array<double, 18 * MaxPieces> adjoint{};
    std::array<double, MaxPieces> durations{};

    MinimumJerkBuffers buffers() {
        return {band.data(), coeffs.data(), adjoint.data(), durations.data(), MaxPieces};
    }
};

class MinimumJerk {
  public:
    explicit MinimumJerk(const MinimumJerkBuffers& buffers);

    // `waypoints` holds pieces - 1 interior points, `durations` holds pieces values. False when
    // pieces is 0 or above the capacity, a duration is not finite and positive, or the system
    // is numerically singular; the previous solution is then invalid.
    [[nodiscard]] bool solve(const traj::KinematicState& start, const traj::KinematicState& end,
                             const Eigen::Vector3d* waypoints, const double* durations,
                             std::size_t pieces);

    std::size_t piece_count() const { return pieces_; }
    double duration(std::size_t i) const { return buffers_.durations[i]; }
    traj::PieceCoefficients coefficients(std::size_t i) const;
    traj::PolynomialPiece piece(std::size_t i) const;

    // Row-major 6 x 3 coefficients of piece i (row k: t^k; columns x, y, z), 18 doubles.
    const double* coefficient_data(std::size_t i) const { return buffers_.coeffs + 18 * i; }

    // Sum over pieces of the integral of |p'''(t)|^2.
    double jerk_energy() const;

    // dK/dc of the current solution, same layout as the coefficients (piece i at 18 i).
    double* coefficient_gradient(std::size_t i) { return buffers_.adjoint + 18 * i; }
    void clear_coefficient_gradient();
    // Adds the jerk energy's dK/dc to coefficient_gradient() and its explicit dK/dT_i to
    // grad_durations[i]; returns the energy.
    double add_jerk_energy_partials(double* grad_durations);
    // One transposed banded solve: maps the accumulated dK/dc to dK/dq (written, pieces - 1
    // entries) and adds the part of dK/dT that goes through the system to grad_durations
    // (pieces entries, holding the explicit partials). Consumes coefficient_gradient().
    void propagate_gradient(Eigen::Vector3d* grad_waypoints, double* grad_durations);

    // The jerk energy and its full gradient, written (not added) to the outputs.
    double jerk_energy_gradient(Eigen::Vector3d* grad_waypoints, double* grad_durations);

  private:
    MinimumJerkBuffers buffers_;
    BandedLu lu_;
    std::size_t pieces_ = 0;
};

}  // namespace kestrel::backend
