// The vehicle's sensor rig as a file: which V4L2 devices are the target cameras and the depth
// camera, their intrinsics and where they are mounted. Each board ships one
// (boards/<board>/sensors.json, docs/cameras.md); kestrel_flight builds its CameraArray and
// V4l2DepthCamera from it. Device paths are strings, so this lives beside the numeric
// parameter files rather than in them.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "platform_linux/camera/camera_array.hpp"
#include "platform_linux/camera/v4l2_depth_camera.hpp"
#include "platform_linux/camera/v4l2_frame_source.hpp"

namespace kestrel::camera {

// Where a camera sits on the body (FLU): its optical axis turned `yaw_deg` to the left of the
// body's x axis, then tilted `pitch_down_deg` down, then rolled `roll_deg` about itself.
struct CameraMount {
    Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
    double yaw_deg = 0.0;
    double pitch_down_deg = 0.0;
    double roll_deg = 0.0;
};

// Optical (x right, y down, z forward) -> body FLU for a camera mounted as `mount`.
Eigen::Isometry3d optical_to_body(const CameraMount& mount);

struct RigCamera {
    CameraSetup setup;
    V4l2CameraConfig capture;
};

struct SensorRig {
    CameraArrayConfig array;
    std::vector<RigCamera> cameras;
    bool has_depth = false;
    V4l2DepthConfig depth;
};

// The board's rig file (compiled in, like the board's parameter file).
const char* board_sensor_rig_path();

// Parses `path`; false with `error` naming the file, the field and what was expected. Unknown
// fields are errors (a misspelt key must not silently fall back to a default).
bool load_sensor_rig(const std::string& path, SensorRig& rig, std::string& error);
bool parse_sensor_rig(const std::string& text, const std::string& origin, SensorRig& rig,
                      std::string& error);

}  // namespace kestrel::camera
