#include "predict/window_fit.hpp"

namespace kestrel::predict {

void center_window(const IVector<TargetObservation>& window, CenteredWindow& out) {
    const auto n = static_cast<Eigen::Index>(window.size());
    out.count = static_cast<int>(n);
    out.dt.resize(n);
    out.offset.resize(n, 3);
    out.newest = window.back().stamp;
    out.oldest = window.front().stamp;
    out.origin = window.back().position;
    for (Eigen::Index i = 0; i < n; ++i) {
        const TargetObservation& o = window[static_cast<std::size_t>(i)];
        out.dt(i) = (o.stamp - out.newest).seconds();
        out.offset.row(i) = (o.position - out.origin).transpose();
    }
}

void publish_polynomial(const CenteredWindow& window, int degree,
                        const TargetPrediction::Coefficients& centered, double horizon_s,
                        PredictionQuality quality, TargetPrediction& out) {
    TargetPrediction::Coefficients coefficients = centered;
    coefficients.row(0) += window.origin.transpose();
    out.set(window.newest, degree, coefficients, window.oldest,
            window.newest + Duration::from_seconds(horizon_s), quality);
}

}  // namespace kestrel::predict
