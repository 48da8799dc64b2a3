#include "corridor/polyline_path.hpp"

namespace kestrel::corridor {

PolylinePath::PolylinePath(const IVector<Eigen::Vector3d>& points, double speed)
    : points_(points), speed_(speed > 0.0 ? speed : 1.0) {
    for (std::size_t i = 1; i < points_.size(); ++i)
        length_ += (points_[i] - points_[i - 1]).norm();
}

Eigen::Vector3d PolylinePath::position(double t) const {
    if (points_.empty()) return Eigen::Vector3d::Zero();
    double remaining = t * speed_;
    for (std::size_t i = 1; i < points_.size(); ++i) {
        const double segment = (points_[i] - points_[i - 1]).norm();
        if (remaining <= segment && segment > 0.0) {
            return points_[i - 1] + (points_[i] - points_[i - 1]) * (remaining / segment);
        }
        remaining -= segment;
    }
    return points_[points_.size() - 1];
}

}  // namespace kestrel::corridor
