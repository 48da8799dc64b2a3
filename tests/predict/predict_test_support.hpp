// Helpers for the prediction tests: synthetic observation streams.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <functional>
#include <vector>

#include "base/static_vector.hpp"
#include "predict/observation.hpp"

namespace kestrel::predict::test {

inline TargetObservation at(double t, const Eigen::Vector3d& p) {
    TargetObservation o;
    o.stamp = Timestamp::from_seconds(t);
    o.position = p;
    return o;
}

// Observations of `path` at 20 Hz from t0 for `count` samples.
inline std::vector<TargetObservation> sample_path(
    const std::function<Eigen::Vector3d(double)>& path, int count, double t0 = 10.0,
    double period = 0.05) {
    std::vector<TargetObservation> out;
    for (int i = 0; i < count; ++i) {
        const double t = t0 + period * i;
        out.push_back(at(t, path(t)));
    }
    return out;
}

using Window = StaticVector<TargetObservation, 64>;

inline Window window_of(const std::vector<TargetObservation>& obs) {
    Window w;
    for (const auto& o : obs) {
        if (!w.push_back(o)) ADD_FAILURE() << "test window holds at most " << w.capacity();
    }
    return w;
}

}  // namespace kestrel::predict::test
