#include "traj/boundary_quintic.hpp"

#include "base/check.hpp"

namespace kestrel::traj {

PolynomialPiece boundary_quintic(const KinematicState& from, const KinematicState& to,
                                 double duration) {
    KESTREL_CHECK(duration > 0.0);
    const double t = duration;
    const double t2 = t * t;
    // What is left to do after the start state's own Taylor terms.
    const Eigen::Vector3d h = to.p - from.p - from.v * t - 0.5 * from.a * t2;
    const Eigen::Vector3d dv = to.v - from.v - from.a * t;
    const Eigen::Vector3d da = to.a - from.a;
    PolynomialPiece piece;
    piece.duration = duration;
    piece.coeffs.row(0) = from.p.transpose();
    piece.coeffs.row(1) = from.v.transpose();
    piece.coeffs.row(2) = 0.5 * from.a.transpose();
    piece.coeffs.row(3) = ((10.0 * h - 4.0 * t * dv + 0.5 * t2 * da) / (t2 * t)).transpose();
    piece.coeffs.row(4) = ((-15.0 * h + 7.0 * t * dv - t2 * da) / (t2 * t2)).transpose();
    piece.coeffs.row(5) = ((6.0 * h - 3.0 * t * dv + 0.5 * t2 * da) / (t2 * t2 * t)).transpose();
    return piece;
}

}  // namespace kestrel::traj
