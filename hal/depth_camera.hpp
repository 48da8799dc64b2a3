// Hardware abstraction: the forward depth camera. A frame is a 16-bit depth image in millimetres
// with its intrinsics, the camera's extrinsic and the timestamp of the exposure; the tracker adds
// the vehicle pose at that timestamp before the map integrates it.
#pragma once

#include <Eigen/Geometry>

#include "map/map_frames.hpp"

namespace kestrel::hal {

class DepthCamera {
  public:
    // The newest frame since the last call, written into `out` (its depth buffer is owned by the
    // camera and stays valid until the next call); false when there is none. `out.body` and
    // `out.target` are left for the caller to fill.
    virtual bool poll(map::DepthFrame& out) = 0;
    // Camera optical frame (z forward, x right, y down) -> body FLU.
    virtual Eigen::Isometry3d extrinsic() const = 0;

  protected:
    ~DepthCamera() = default;
};

}  // namespace kestrel::hal
