#include "platform_linux/camera/sensor_rig.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace kestrel::camera {
namespace {

std::string board_file(const char* board) {
    return std::string(KESTREL_SOURCE_DIR) + "/boards/" + board + "/sensors.json";
}

TEST(SensorRig, EveryBoardFileParsesToThreeCamerasAndADepthCamera) {
    for (const char* board : {"sitl_x86_64", "jetson_orin_nx", "rpi4"}) {
        SensorRig rig;
        std::string error;
        ASSERT_TRUE(load_sensor_rig(board_file(board), rig, error)) << error;
        ASSERT_EQ(rig.cameras.size(), 3u) << board;
        EXPECT_TRUE(rig.has_depth) << board;
        EXPECT_EQ(rig.array.target_tag_id, 0) << board;
        EXPECT_DOUBLE_EQ(rig.depth.intrinsics.fx, 385.3) << board;
        // The array's middle camera looks forward, the others 60 degrees to either side.
        const Eigen::Vector3d left = rig.cameras[0].setup.camera_to_body.linear().col(2);
        const Eigen::Vector3d ahead = rig.cameras[1].setup.camera_to_body.linear().col(2);
        EXPECT_NEAR(std::atan2(left.y(), left.x()), M_PI / 3, 1e-12) << board;
        EXPECT_NEAR(ahead.x(), 1.0, 1e-12) << board;
    }
}

TEST(SensorRig, ForwardMountHasTheDocumentedOpticalAxes) {
    CameraMount mount;
    mount.position_m = Eigen::Vector3d(0.1, -0.02, 0.03);
    const Eigen::Isometry3d t = optical_to_body(mount);
    const Eigen::Matrix3d r = t.linear();
    EXPECT_TRUE(r.col(0).isApprox(Eigen::Vector3d(0, -1, 0), 1e-12));  // x right -> -y body
    EXPECT_TRUE(r.col(1).isApprox(Eigen::Vector3d(0, 0, -1), 1e-12));  // y down -> -z body
    EXPECT_TRUE(r.col(2).isApprox(Eigen::Vector3d(1, 0, 0), 1e-12));   // z forward -> +x body
    EXPECT_TRUE(t.translation().isApprox(mount.position_m));
}

TEST(SensorRig, YawTurnsLeftAndPitchTiltsDown) {
    CameraMount mount;
    mount.yaw_deg = 90.0;
    EXPECT_TRUE(optical_to_body(mount).linear().col(2).isApprox(Eigen::Vector3d(0, 1, 0), 1e-12));
    mount.yaw_deg = 0.0;
    mount.pitch_down_deg = 30.0;
    const Eigen::Vector3d axis = optical_to_body(mount).linear().col(2);
    EXPECT_NEAR(axis.x(), std::cos(M_PI / 6), 1e-12);
    EXPECT_NEAR(axis.z(), -std::sin(M_PI / 6), 1e-12);
    // Rolling about the optical axis leaves the axis where it was.
    mount.roll_deg = 45.0;
    EXPECT_TRUE(optical_to_body(mount).linear().col(2).isApprox(axis, 1e-12));
}

void expect_error(const std::string& text, const std::string& expected_part) {
    SensorRig rig;
    std::string error;
    EXPECT_FALSE(parse_sensor_rig(text, "rig.json", rig, error)) << text;
    EXPECT_NE(error.find("rig.json: "), std::string::npos) << error;
    EXPECT_NE(error.find(expected_part), std::string::npos) << error;
}

TEST(SensorRig, BadFilesNameTheFieldAndWhatWasExpected) {
    const std::string camera = R"({"device": "/dev/video0", "intrinsics": [1, 1, 0, 0]})";
    expect_error("{", "not valid JSON");
    expect_error(R"({"cameras": []})", "field `cameras`: unknown field");
    expect_error(R"({"target_cameras": {"cameras": [{"device": "/dev/video0"}]}})",
                 "field `target_cameras.cameras[0].intrinsics`: required");
    expect_error(R"({"target_cameras": {"cameras": [{"intrinsics": [1, 1, 0, 0]}]}})",
                 "field `target_cameras.cameras[0].device`: required");
    expect_error(R"({"target_cameras": {"cameras": [{"device": "/dev/video0", "format": "rgb",
                 "intrinsics": [1, 1, 0, 0]}]}})",
                 "field `target_cameras.cameras[0].format`: expected \"grey\" or \"yuyv\"");
    expect_error(R"({"target_cameras": {"cameras": [{"device": "/dev/video0",
                 "intrinsics": [0, 1, 0, 0]}]}})",
                 "fx, fy > 0");
    expect_error(R"({"target_cameras": {"cameras": [{"device": "/dev/video0", "yaw": 3,
                 "intrinsics": [1, 1, 0, 0]}]}})",
                 "field `target_cameras.cameras[0].yaw`: unknown field");
    expect_error(R"({"target_cameras": {"cameras": [)" + camera + "," + camera + "," + camera +
                     "," + camera + "]}}",
                 "at most 3 cameras");
    expect_error(
        R"({"target_cameras": {"cameras": [{"id": 1, "device": "a", "intrinsics": [1, 1, 0, 0]},
                 {"id": 1, "device": "b", "intrinsics": [1, 1, 0, 0]}]}})",
        "field `target_cameras.cameras[1].id`: duplicate camera id");
    expect_error(R"({"target_cameras": {"tag_size_m": -1, "cameras": []}})",
                 "field `target_cameras.tag_size_m`: expected a number in");
    expect_error(R"({"depth_camera": {"device": "/dev/video6"}})",
                 "field `depth_camera.intrinsics`: required");
}

TEST(SensorRig, AMissingFileIsAnError) {
    SensorRig rig;
    std::string error;
    EXPECT_FALSE(load_sensor_rig("/nonexistent/sensors.json", rig, error));
    EXPECT_NE(error.find("/nonexistent/sensors.json: cannot be read"), std::string::npos);
}

TEST(SensorRig, CamerasWithoutDepthAreAllowed) {
    SensorRig rig;
    std::string error;
    ASSERT_TRUE(parse_sensor_rig(R"({"target_cameras": {"cameras": [{"device": "/dev/video0",
        "intrinsics": [300, 300, 320, 240], "format": "yuyv"}]}})",
                                 "rig.json", rig, error))
        << error;
    ASSERT_EQ(rig.cameras.size(), 1u);
    EXPECT_EQ(rig.cameras[0].setup.id, 0);
    EXPECT_EQ(rig.cameras[0].capture.format, PixelFormat::kYuyv);
    EXPECT_FALSE(rig.has_depth);
}

}  // namespace
}  // namespace kestrel::camera
