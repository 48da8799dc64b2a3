// A predicted target trajectory: one polynomial per axis in powers of (t - reference), valid on
// [valid_from, valid_until]. Every prediction method hands its answer over in this form, so the
// planner reads all of them alike.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "base/time.hpp"

namespace kestrel::predict {

enum class PredictionQuality : std::uint8_t {
    kNone,      // nothing predicted yet (too few observations since the last restart)
    kGood,      // the newest fit reached its optimum
    kDegraded,  // the newest fit ran out of its work budget; feasible but not optimal
    kStale,     // newer observations were rejected or their fit failed; this is an older answer
};

const char* to_string(PredictionQuality quality);

class TargetPrediction {
  public:
    static constexpr int kMaxDegree = 7;
    using Coefficients = Eigen::Matrix<double, kMaxDegree + 1, 3>;  // row j multiplies dt^j

    // Replaces the prediction. Rows above `degree` must be zero.
    void set(Timestamp reference, int degree, const Coefficients& coefficients,
             Timestamp valid_from, Timestamp valid_until, PredictionQuality quality);
    void clear() { *this = TargetPrediction(); }
    void mark_stale() {
        if (quality_ != PredictionQuality::kNone) quality_ = PredictionQuality::kStale;
    }

    bool has_value() const { return quality_ != PredictionQuality::kNone; }
    bool covers(Timestamp t) const { return has_value() && t >= valid_from_ && t <= valid_until_; }
    PredictionQuality quality() const { return quality_; }
    Timestamp reference() const { return reference_; }
    Timestamp valid_from() const { return valid_from_; }
    Timestamp valid_until() const { return valid_until_; }
    // `t` moved into [valid_from, valid_until]: where the prediction holds the target at a time
    // before its span or after it.
    Timestamp clamp_time(Timestamp t) const {
        return t < valid_from_ ? valid_from_ : (t > valid_until_ ? valid_until_ : t);
    }
    int degree() const { return degree_; }
    const Coefficients& coefficients() const { return coefficients_; }

    // Derivative `order` (0 position, 1 velocity, 2 acceleration) at `dt` seconds after the
    // reference. Meaningful inside the validity window; outside it the polynomial extrapolates.
    Eigen::Vector3d derivative_at_offset(double dt, int order) const;
    Eigen::Vector3d position(Timestamp t) const { return derivative_at(t, 0); }
    Eigen::Vector3d velocity(Timestamp t) const { return derivative_at(t, 1); }
    Eigen::Vector3d acceleration(Timestamp t) const { return derivative_at(t, 2); }

  private:
    Eigen::Vector3d derivative_at(Timestamp t, int order) const {
        return derivative_at_offset((t - reference_).seconds(), order);
    }

    Coefficients coefficients_ = Coefficients::Zero();
    int degree_ = 0;
    Timestamp reference_;
    Timestamp valid_from_;
    Timestamp valid_until_;
    PredictionQuality quality_ = PredictionQuality::kNone;
};

}  // namespace kestrel::predict
