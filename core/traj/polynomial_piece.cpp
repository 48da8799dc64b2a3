#include "traj/polynomial_piece.hpp"

#include "base/check.hpp"

namespace kestrel::traj {

namespace {

// Row vector of d^n/dt^n [1, t, ..., t^5] at t.
Eigen::Matrix<double, 1, kPieceCoefficients> basis(double t, int derivative) {
    Eigen::Matrix<double, 1, kPieceCoefficients> b =
        Eigen::Matrix<double, 1, kPieceCoefficients>::Zero();
    for (int k = derivative; k < kPieceCoefficients; ++k) {
        double factor = 1.0;
        for (int j = 0; j < derivative; ++j) factor *= static_cast<double>(k - j);
        double power = 1.0;
        for (int j = 0; j < k - derivative; ++j) power *= t;
        b(k) = factor * power;
    }
    return b;
}

}  // namespace

Eigen::Vector3d PolynomialPiece::position(double t) const {
    return (basis(t, 0) * coeffs).transpose();
}
Eigen::Vector3d PolynomialPiece::velocity(double t) const {
    return (basis(t, 1) * coeffs).transpose();
}
Eigen::Vector3d PolynomialPiece::acceleration(double t) const {
    return (basis(t, 2) * coeffs).transpose();
}
Eigen::Vector3d PolynomialPiece::jerk(double t) const { return (basis(t, 3) * coeffs).transpose(); }

KinematicState PolynomialPiece::state(double t) const {
    KinematicState s;
    s.p = position(t);
    s.v = velocity(t);
    s.a = acceleration(t);
    return s;
}

const PolynomialPiece& TrajectoryView::piece(std::size_t i) const {
    KESTREL_CHECK(i < count_);
    return pieces_[i];
}

double TrajectoryView::duration() const {
    double total = 0.0;
    for (std::size_t i = 0; i < count_; ++i) total += pieces_[i].duration;
    return total;
}

std::size_t TrajectoryView::locate(double t, double& local_t) const {
    KESTREL_CHECK(count_ > 0);
    if (!(t > 0.0)) {  // also catches NaN
        local_t = 0.0;
        return 0;
    }
    double start = 0.0;
    for (std::size_t i = 0; i + 1 < count_; ++i) {
        if (t <= start + pieces_[i].duration) {
            local_t = t - start;
            return i;
        }
        start += pieces_[i].duration;
    }
    const double d = pieces_[count_ - 1].duration;
    local_t = t - start > d ? d : t - start;
    return count_ - 1;
}

Eigen::Vector3d TrajectoryView::position(double t) const {
    double local = 0.0;
    const std::size_t i = locate(t, local);
    return pieces_[i].position(local);
}
Eigen::Vector3d TrajectoryView::velocity(double t) const {
    double local = 0.0;
    const std::size_t i = locate(t, local);
    return pieces_[i].velocity(local);
}
Eigen::Vector3d TrajectoryView::acceleration(double t) const {
    double local = 0.0;
    const std::size_t i = locate(t, local);
    return pieces_[i].acceleration(local);
}
Eigen::Vector3d TrajectoryView::jerk(double t) const {
    double local = 0.0;
    const std::size_t i = locate(t, local);
    return pieces_[i].jerk(local);
}
KinematicState TrajectoryView::state(double t) const {
    double local = 0.0;
    const std::size_t i = locate(t, local);
    return pieces_[i].state(local);
}

}  // namespace kestrel::traj
