#include "platform_linux/sim/target_path.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace kestrel::sim {

Eigen::Vector3d hermite(const Eigen::Vector3d& p0, const Eigen::Vector3d& m0,
                        const Eigen::Vector3d& p1, const Eigen::Vector3d& m1, double s, int order) {
    const double s2 = s * s, s3 = s2 * s;
    switch (order) {
        case 0:
            return (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * m0 + (-2 * s3 + 3 * s2) * p1 +
                   (s3 - s2) * m1;
        case 1:
            return (6 * s2 - 6 * s) * p0 + (3 * s2 - 4 * s + 1) * m0 + (-6 * s2 + 6 * s) * p1 +
                   (3 * s2 - 2 * s) * m1;
        default:
            return (12 * s - 6) * p0 + (6 * s - 4) * m0 + (-12 * s + 6) * p1 + (6 * s - 2) * m1;
    }
}

SampledTargetPath::SampledTargetPath(std::vector<TargetSample> samples, double step_s)
    : samples_(std::move(samples)), step_s_(step_s) {
    if (samples_.empty() || !(step_s_ > 0.0)) {
        throw std::invalid_argument("SampledTargetPath: needs samples and a positive step");
    }
}

Eigen::Vector3d SampledTargetPath::eval(double t, int order) const {
    const double u = (t - samples_.front().t) / step_s_;
    const auto last = static_cast<double>(samples_.size() - 1);
    if (!(u > 0.0) || !(u < last)) {  // outside (or NaN): waiting at an end
        if (order > 0) return Eigen::Vector3d::Zero();
        return u > 0.0 ? samples_.back().position : samples_.front().position;
    }
    const auto i = static_cast<std::size_t>(std::floor(u));
    const double s = u - static_cast<double>(i);
    const TargetSample& a = samples_[i];
    const TargetSample& b = samples_[i + 1];
    const Eigen::Vector3d v =
        hermite(a.position, a.velocity * step_s_, b.position, b.velocity * step_s_, s, order);
    return order == 0 ? v : Eigen::Vector3d(v / std::pow(step_s_, order));
}

}  // namespace kestrel::sim
