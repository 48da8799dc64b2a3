// A target observation in the world frame (ENU, metres), stamped on the monotonic clock.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "base/time.hpp"

namespace kestrel::predict {

struct TargetObservation {
    Timestamp stamp;
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
};

// Why an observation was thrown away; counted per reason by the predictor.
enum class ObservationReject : std::uint8_t {
    kNotFinite,      // NaN or Inf in the position
    kDuplicateTime,  // same timestamp as the newest kept observation
    kOutOfOrder,     // older than the newest kept observation
    kOutlier,        // farther from the current prediction than the target could have moved
    kCount,
};

const char* to_string(ObservationReject reason);

}  // namespace kestrel::predict
