#include "backend/minimum_jerk.hpp"

#include <cmath>

#include "base/check.hpp"

namespace kestrel::backend {

namespace {

using RowCoefficients = Eigen::Matrix<double, 6, 3, Eigen::RowMajor>;

// Rows of the system (M pieces, piece i has columns 6i..6i+5 for coefficients of t^0..t^5):
//   0..2            start p, v, a of piece 0
//   6i+3, 6i+4      continuity of the 3rd and 4th derivative between pieces i and i+1
//   6i+5            piece i ends at waypoint q_{i+1}
//   6i+6..6i+8      continuity of position, velocity, acceleration between pieces i and i+1
//   6M-3..6M-1      end p, v, a of piece M-1
// This order keeps every pivot of an unpivoted LU nonzero.
void fill_system(BandedLu& a, const double* durations, std::size_t m) {
    a.at(0, 0) = 1.0;
    a.at(1, 1) = 1.0;
    a.at(2, 2) = 2.0;
    for (std::size_t i = 0; i + 1 < m; ++i) {
        const double t1 = durations[i];
        const double t2 = t1 * t1;
        const double t3 = t2 * t1;
        const double t4 = t3 * t1;
        const double t5 = t4 * t1;
        const std::size_t c = 6 * i;
        const std::size_t r = 6 * i + 3;
        a.at(r, c + 3) = 6.0;
        a.at(r, c + 4) = 24.0 * t1;
        a.at(r, c + 5) = 60.0 * t2;
        a.at(r, c + 9) = -6.0;
        a.at(r + 1, c + 4) = 24.0;
        a.at(r + 1, c + 5) = 120.0 * t1;
        a.at(r + 1, c + 10) = -24.0;
        const double pos[6] = {1.0, t1, t2, t3, t4, t5};
        for (std::size_t k = 0; k < 6; ++k) {
            a.at(r + 2, c + k) = pos[k];
            a.at(r + 3, c + k) = pos[k];
        }
        a.at(r + 3, c + 6) = -1.0;
        const double vel[5] = {1.0, 2.0 * t1, 3.0 * t2, 4.0 * t3, 5.0 * t4};
        for (std::size_t k = 0; k < 5; ++k) a.at(r + 4, c + 1 + k) = vel[k];
        a.at(r + 4, c + 7) = -1.0;
        const double acc[4] = {2.0, 6.0 * t1, 12.0 * t2, 20.0 * t3};
        for (std::size_t k = 0; k < 4; ++k) a.at(r + 5, c + 2 + k) = acc[k];
        a.at(r + 5, c + 8) = -2.0;
    }
    const double t1 = durations[m - 1];
    const double t2 = t1 * t1;
    const double t3 = t2 * t1;
    const double t4 = t3 * t1;
    const double t5 = t4 * t1;
    const std::size_t c = 6 * (m - 1);
    const std::size_t r = 6 * m - 3;
    const double pos[6] = {1.0, t1, t2, t3, t4, t5};
    for (std::size_t k = 0; k < 6; ++k) a.at(r, c + k) = pos[k];
    const double vel[5] = {1.0, 2.0 * t1, 3.0 * t2, 4.0 * t3, 5.0 * t4};
    for (std::size_t k = 0; k < 5; ++k) a.at(r + 1, c + 1 + k) = vel[k];
    const double acc[4] = {2.0, 6.0 * t1, 12.0 * t2, 20.0 * t3};
    for (std::size_t k = 0; k < 4; ++k) a.at(r + 2, c + 2 + k) = acc[k];
}

void set_row(double* rhs, std::size_t row, const Eigen::Vector3d& v) {
    for (int d = 0; d < 3; ++d) rhs[3 * row + static_cast<std::size_t>(d)] = v(d);
}

}  // namespace

MinimumJerk::MinimumJerk(const MinimumJerkBuffers& buffers)
    : buffers_(buffers),
      lu_(buffers.band, 6 * buffers.max_pieces, kJerkBandLower, kJerkBandUpper) {}

bool MinimumJerk::solve(const traj::KinematicState& start, const traj::KinematicState& end,
                        const Eigen::Vector3d* waypoints, const double* durations,
                        std::size_t pieces) {
    pieces_ = 0;
    if (pieces == 0 || pieces > buffers_.max_pieces) return false;
    for (std::size_t i = 0; i < pieces; ++i) {
        if (!std::isfinite(durations[i]) || !(durations[i] > 0.0)) return false;
        buffers_.durations[i] = durations[i];
    }
    const std::size_t n = 6 * pieces;
    if (!lu_.reset(n)) return false;
    fill_system(lu_, durations, pieces);
    if (!lu_.factorize()) return false;
    double* rhs = buffers_.coeffs;
    for (std::size_t k = 0; k < 3 * n; ++k) rhs[k] = 0.0;
    set_row(rhs, 0, start.p);
    set_row(rhs, 1, start.v);
    set_row(rhs, 2, start.a);
    for (std::size_t i = 0; i + 1 < pieces; ++i) set_row(rhs, 6 * i + 5, waypoints[i]);
    set_row(rhs, n - 3, end.p);
    set_row(rhs, n - 2, end.v);
    set_row(rhs, n - 1, end.a);
    lu_.solve(rhs);
    for (std::size_t k = 0; k < 3 * n; ++k) {
        if (!std::isfinite(rhs[k])) return false;
    }
    pieces_ = pieces;
    return true;
}

traj::PieceCoefficients MinimumJerk::coefficients(std::size_t i) const {
    KESTREL_CHECK(i < pieces_);
    return Eigen::Map<const RowCoefficients>(buffers_.coeffs + 18 * i);
}

traj::PolynomialPiece MinimumJerk::piece(std::size_t i) const {
    traj::PolynomialPiece p;
    p.coeffs = coefficients(i);
    p.duration = buffers_.durations[i];
    return p;
}

double MinimumJerk::jerk_energy() const {
    double energy = 0.0;
    for (std::size_t i = 0; i < pieces_; ++i) {
        const Eigen::Map<const RowCoefficients> c(buffers_.coeffs + 18 * i);
        const double t1 = buffers_.durations[i];
        const double t2 = t1 * t1;
        const double t3 = t2 * t1;
        const double t4 = t3 * t1;
        const double t5 = t4 * t1;
        energy += 36.0 * c.row(3).squaredNorm() * t1 + 144.0 * c.row(3).dot(c.row(4)) * t2 +
                  192.0 * c.row(4).squaredNorm() * t3 + 240.0 * c.row(3).dot(c.row(5)) * t3 +
                  720.0 * c.row(4).dot(c.row(5)) * t4 + 720.0 * c.row(5).squaredNorm() * t5;
    }
    return energy;
}

void MinimumJerk::clear_coefficient_gradient() {
    for (std::size_t k = 0; k < 18 * pieces_; ++k) buffers_.adjoint[k] = 0.0;
}

double MinimumJerk::add_jerk_energy_partials(double* grad_durations) {
    KESTREL_CHECK(pieces_ > 0);
    for (std::size_t i = 0; i < pieces_; ++i) {
        const Eigen::Map<const RowCoefficients> c(buffers_.coeffs + 18 * i);
        Eigen::Map<RowCoefficients> gc(buffers_.adjoint + 18 * i);
        const double t1 = buffers_.durations[i];
        const double t2 = t1 * t1;
        const double t3 = t2 * t1;
        const double t4 = t3 * t1;
        const double t5 = t4 * t1;
        gc.row(3) += 72.0 * c.row(3) * t1 + 144.0 * c.row(4) * t2 + 240.0 * c.row(5) * t3;
        gc.row(4) += 144.0 * c.row(3) * t2 + 384.0 * c.row(4) * t3 + 720.0 * c.row(5) * t4;
        gc.row(5) += 240.0 * c.row(3) * t3 + 720.0 * c.row(4) * t4 + 1440.0 * c.row(5) * t5;
        grad_durations[i] +=
            36.0 * c.row(3).squaredNorm() + 288.0 * c.row(3).dot(c.row(4)) * t1 +
            576.0 * c.row(4).squaredNorm() * t2 + 720.0 * c.row(3).dot(c.row(5)) * t2 +
            2880.0 * c.row(4).dot(c.row(5)) * t3 + 3600.0 * c.row(5).squaredNorm() * t4;
    }
    return jerk_energy();
}

void MinimumJerk::propagate_gradient(Eigen::Vector3d* grad_waypoints, double* grad_durations) {
    KESTREL_CHECK(pieces_ > 0);
    const std::size_t m = pieces_;
    double* g = buffers_.adjoint;
    lu_.solve_transposed(g);  // g is now the adjoint G = A^-T dK/dc
    const auto adjoint_row = [g](std::size_t r) {
        return Eigen::Map<const Eigen::RowVector3d>(g + 3 * r);
    };
    for (std::size_t i = 0; i + 1 < m; ++i) {
        grad_waypoints[i] = adjoint_row(6 * i + 5).transpose();
    }
    for (std::size_t i = 0; i < m; ++i) {
        const Eigen::Map<const RowCoefficients> c(buffers_.coeffs + 18 * i);
        const double t1 = buffers_.durations[i];
        const double t2 = t1 * t1;
        const double t3 = t2 * t1;
        const double t4 = t3 * t1;
        // Derivatives of the piece's end position, velocity, acceleration rows with respect to
        // T_i are the end velocity, acceleration and jerk.
        const Eigen::RowVector3d vel = c.row(1) + 2.0 * t1 * c.row(2) + 3.0 * t2 * c.row(3) +
                                       4.0 * t3 * c.row(4) + 5.0 * t4 * c.row(5);
        const Eigen::RowVector3d acc =
            2.0 * c.row(2) + 6.0 * t1 * c.row(3) + 12.0 * t2 * c.row(4) + 20.0 * t3 * c.row(5);
        const Eigen::RowVector3d jerk =
            6.0 * c.row(3) + 24.0 * t1 * c.row(4) + 60.0 * t2 * c.row(5);
        double through_system = 0.0;
        if (i + 1 < m) {
            const std::size_t r = 6 * i + 3;
            const Eigen::RowVector3d snap_dt = 24.0 * c.row(4) + 120.0 * t1 * c.row(5);
            const Eigen::RowVector3d crackle_dt = 120.0 * c.row(5);
            through_system = adjoint_row(r).dot(snap_dt) + adjoint_row(r + 1).dot(crackle_dt) +
                             adjoint_row(r + 2).dot(vel) + adjoint_row(r + 3).dot(vel) +
                             adjoint_row(r + 4).dot(acc) + adjoint_row(r + 5).dot(jerk);
        } else {
            const std::size_t r = 6 * m - 3;
            through_system = adjoint_row(r).dot(vel) + adjoint_row(r + 1).dot(acc) +
                             adjoint_row(r + 2).dot(jerk);
        }
        grad_durations[i] -= through_system;
    }
}

double MinimumJerk::jerk_energy_gradient(Eigen::Vector3d* grad_waypoints, double* grad_durations) {
    KESTREL_CHECK(pieces_ > 0);
    clear_coefficient_gradient();
    for (std::size_t i = 0; i < pieces_; ++i) grad_durations[i] = 0.0;
    const double energy = add_jerk_energy_partials(grad_durations);
    propagate_gradient(grad_waypoints, grad_durations);
    return energy;
}

}  // namespace kestrel::backend
