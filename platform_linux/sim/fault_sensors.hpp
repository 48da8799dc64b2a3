// The sensor faults between the simulated sensors and the flight stack: decorators of the hal
// interfaces that ask the FaultInjector what to drop, move or invalidate. Without an active
// fault they pass everything through unchanged.
#pragma once

#include <cstdint>
#include <vector>

#include "hal/depth_camera.hpp"
#include "hal/target_cameras.hpp"
#include "platform_linux/sim/fault_injector.hpp"

namespace kestrel::sim {

class FaultyTargetCameras final : public hal::TargetCameras {
  public:
    // Both must outlive this object.
    FaultyTargetCameras(hal::TargetCameras& cameras, FaultInjector& faults)
        : cameras_(cameras), faults_(faults) {}

    std::size_t poll(IVector<hal::TargetDetection>& out) override;
    Result<Eigen::Isometry3d> extrinsic(std::uint8_t camera_id) const override {
        return cameras_.extrinsic(camera_id);
    }

  private:
    hal::TargetCameras& cameras_;
    FaultInjector& faults_;
};

class FaultyDepthCamera final : public hal::DepthCamera {
  public:
    // Both must outlive this object.
    FaultyDepthCamera(hal::DepthCamera& camera, FaultInjector& faults)
        : camera_(camera), faults_(faults) {}

    // depth_missing: the frame is taken from the camera and thrown away; depth_nan: the frame
    // is copied and a share of its readings set invalid.
    bool poll(map::DepthFrame& out) override;
    Eigen::Isometry3d extrinsic() const override { return camera_.extrinsic(); }

  private:
    hal::DepthCamera& camera_;
    FaultInjector& faults_;
    std::vector<std::uint16_t> copy_;  // sized at the first corrupted frame
};

}  // namespace kestrel::sim
