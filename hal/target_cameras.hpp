// Hardware abstraction: the target cameras (an array of AprilTag cameras). Detections carry the
// camera they came from and their own timestamp; the tracker puts them into the world frame with
// the camera's extrinsic and the vehicle pose at that timestamp.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

#include "base/static_vector.hpp"
#include "base/status.hpp"
#include "base/time.hpp"

namespace kestrel::hal {

struct TargetDetection {
    std::uint8_t camera_id = 0;
    Timestamp stamp;
    std::uint16_t tag_id = 0;
    Eigen::Vector3d position = Eigen::Vector3d::Zero();  // tag centre, camera optical frame
    Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // tag -> camera
};

class TargetCameras {
  public:
    // Appends the detections that arrived since the last call (at most the free space of `out`;
    // the rest wait for the next call). Returns how many were appended.
    virtual std::size_t poll(IVector<TargetDetection>& out) = 0;
    // Camera (optical frame) -> body (FLU) transform; kNotFound for an unknown camera.
    virtual Result<Eigen::Isometry3d> extrinsic(std::uint8_t camera_id) const = 0;

  protected:
    ~TargetCameras() = default;
};

}  // namespace kestrel::hal
