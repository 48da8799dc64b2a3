#include "predict/prediction.hpp"

#include "base/check.hpp"
#include "predict/observation.hpp"

namespace kestrel::predict {

const char* to_string(PredictionQuality quality) {
    switch (quality) {
        case PredictionQuality::kNone:
            return "none";
        case PredictionQuality::kGood:
            return "good";
        case PredictionQuality::kDegraded:
            return "degraded";
        case PredictionQuality::kStale:
            return "stale";
    }
    return "unknown";
}

const char* to_string(ObservationReject reason) {
    switch (reason) {
        case ObservationReject::kNotFinite:
            return "not_finite";
        case ObservationReject::kDuplicateTime:
            return "duplicate_time";
        case ObservationReject::kOutOfOrder:
            return "out_of_order";
        case ObservationReject::kOutlier:
            return "outlier";
        case ObservationReject::kCount:
            break;
    }
    return "unknown";
}

void TargetPrediction::set(Timestamp reference, int degree, const Coefficients& coefficients,
                           Timestamp valid_from, Timestamp valid_until, PredictionQuality quality) {
    KESTREL_CHECK(degree >= 0 && degree <= kMaxDegree);
    coefficients_ = coefficients;
    degree_ = degree;
    reference_ = reference;
    valid_from_ = valid_from;
    valid_until_ = valid_until;
    quality_ = quality;
}

Eigen::Vector3d TargetPrediction::derivative_at_offset(double dt, int order) const {
    // Horner's rule on the order-th derivative: d^k/dt^k sum a_j dt^j = sum j!/(j-k)! a_j dt^(j-k).
    Eigen::Vector3d value = Eigen::Vector3d::Zero();
    for (int j = degree_; j >= order; --j) {
        double factor = 1.0;
        for (int m = 0; m < order; ++m) factor *= static_cast<double>(j - m);
        value = value * dt + factor * coefficients_.row(j).transpose();
    }
    return value;
}

}  // namespace kestrel::predict
