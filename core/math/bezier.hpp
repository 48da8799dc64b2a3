#pragma once

// Bezier curve of run-time degree n <= kMaxBezierDegree in Dim dimensions, defined on the time
// span [t0, t0 + T]. Evaluation at any absolute time t; outside the span the curve is
// extrapolated as the same polynomial. Construct through the checked factory create().

#include <Eigen/Core>
#include <cmath>
#include <limits>

#include "math/bernstein.hpp"
#include "math/math_status.hpp"

namespace kestrel::math {

template <int Dim>
class BezierCurve {
    static_assert(Dim >= 1, "BezierCurve needs at least one dimension");

  public:
    using Point = Eigen::Matrix<double, Dim, 1>;
    // One row per control point; rows() == degree + 1.
    using ControlPoints =
        Eigen::Matrix<double, Eigen::Dynamic, Dim, Eigen::ColMajor, kMaxControlPoints, Dim>;

    // Valid placeholder: degree 0, identically zero, span [0, 1].
    BezierCurve() : control_points_(ControlPoints::Zero(1, Dim)) {}

    // Degree is control_points.rows() - 1. Checks: non-null output, 1..8 rows (kInvalidDegree),
    // Dim columns, finite start_time and control points, finite duration > 0.
    // *curve is written only on kOk.
    template <typename Derived>
    static MathStatus create(double start_time, double duration,
                             const Eigen::MatrixBase<Derived>& control_points, BezierCurve* curve) {
        if (curve == nullptr) {
            return MathStatus::kNullOutput;
        }
        const Eigen::Index rows = control_points.rows();
        if (rows < 1 || rows > kMaxControlPoints) {
            return MathStatus::kInvalidDegree;
        }
        if (control_points.cols() != Dim) {
            return MathStatus::kInvalidDimension;
        }
        if (!std::isfinite(duration) || !(duration > 0.0)) {
            return MathStatus::kInvalidDuration;
        }
        if (!std::isfinite(start_time)) {
            return MathStatus::kNonFiniteInput;
        }
        ControlPoints copied(rows, Dim);
        for (Eigen::Index i = 0; i < rows; ++i) {
            for (Eigen::Index d = 0; d < Dim; ++d) {
                const double value = static_cast<double>(control_points.coeff(i, d));
                if (!std::isfinite(value)) {
                    return MathStatus::kNonFiniteInput;
                }
                copied(i, d) = value;
            }
        }
        curve->control_points_ = copied;
        curve->start_time_ = start_time;
        curve->duration_ = duration;
        return MathStatus::kOk;
    }

    int degree() const { return static_cast<int>(control_points_.rows()) - 1; }
    double start_time() const { return start_time_; }
    double duration() const { return duration_; }
    double end_time() const { return start_time_ + duration_; }
    const ControlPoints& control_points() const { return control_points_; }

    // Normalized parameter s = (t - t0) / T; s in [0, 1] on the span.
    double normalized_time(double t) const { return (t - start_time_) / duration_; }

    // k-th time derivative at absolute time t (k = 0: position). Zero for k > degree.
    // Returns NaN components for non-finite t or k < 0 (never crashes).
    Point derivative(double t, int derivative_order) const {
        BasisRow row;
        if (bezier_basis_row(degree(), start_time_, duration_, t, derivative_order, &row) !=
            MathStatus::kOk) {
            return Point::Constant(std::numeric_limits<double>::quiet_NaN());
        }
        Point result = Point::Zero();
        // Explicit loop: fixed summation order keeps results bit-reproducible across builds.
        for (Eigen::Index i = 0; i < row.size(); ++i) {
            for (Eigen::Index d = 0; d < Dim; ++d) {
                result(d) += row(i) * control_points_(i, d);
            }
        }
        return result;
    }

    Point position(double t) const { return derivative(t, 0); }
    Point velocity(double t) const { return derivative(t, 1); }
    Point acceleration(double t) const { return derivative(t, 2); }

    // The k-th derivative as a Bezier curve of degree max(n - k, 0) on the same span
    // (hodograph; control points D_k c with D_k from bezier_derivative_matrix, i.e. time-scaled).
    // For k > n this is the degree-0 zero curve. Fails only for k < 0 or null output.
    MathStatus derivative_curve(int derivative_order, BezierCurve* curve) const {
        if (curve == nullptr) {
            return MathStatus::kNullOutput;
        }
        BoundedMatrix difference;
        const MathStatus status =
            bezier_derivative_matrix(degree(), duration_, derivative_order, &difference);
        if (status != MathStatus::kOk) {
            return status;
        }
        ControlPoints derived = ControlPoints::Zero(difference.rows(), Dim);
        for (Eigen::Index r = 0; r < difference.rows(); ++r) {
            for (Eigen::Index i = 0; i < difference.cols(); ++i) {
                for (Eigen::Index d = 0; d < Dim; ++d) {
                    derived(r, d) += difference(r, i) * control_points_(i, d);
                }
            }
        }
        curve->control_points_ = derived;
        curve->start_time_ = start_time_;
        curve->duration_ = duration_;
        return MathStatus::kOk;
    }

    // Velocity control points (n/T) (c_{i+1} - c_i) as a degree n-1 curve.
    BezierCurve velocity_curve() const { return derivative_curve_or_zero(1); }
    // Acceleration control points n(n-1)/T^2 (c_{i+2} - 2 c_{i+1} + c_i) as a degree n-2 curve.
    BezierCurve acceleration_curve() const { return derivative_curve_or_zero(2); }

  private:
    BezierCurve derivative_curve_or_zero(int derivative_order) const {
        BezierCurve result;
        // Cannot fail for a positive order on a valid curve; keep the zero curve otherwise.
        (void)derivative_curve(derivative_order, &result);
        return result;
    }

    ControlPoints control_points_;
    double start_time_ = 0.0;
    double duration_ = 1.0;
};

using BezierCurve1 = BezierCurve<1>;
using BezierCurve3 = BezierCurve<3>;

extern template class BezierCurve<1>;
extern template class BezierCurve<3>;

}  // namespace kestrel::math
