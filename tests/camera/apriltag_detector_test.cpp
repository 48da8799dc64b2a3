// AprilTag round trip: tags rendered from the library's own tag36h11 family data, in the pose
// of a known camera, go through the detector and must come back where they were put.
#include "platform_linux/camera/apriltag_detector.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "math/constants.hpp"
#include "tag_render.hpp"

namespace kestrel::camera {
namespace {

using kestrel::math::kDegToRad;

struct PoseCase {
    Eigen::Vector3d position;
    double roll, pitch, yaw;
};

TEST(AprilTagDetector, RoundTripAtTwoMetresWithinOneCentimetre) {
    AprilTagConfig config;
    config.tag_size_m = 0.16;
    AprilTagDetector detector(config);
    test::TagScene scene;
    scene.tag_id = 7;
    scene.tag_size_m = config.tag_size_m;
    const PoseCase cases[] = {
        {{0.0, 0.0, 2.0}, 0.0, 0.0, 0.0},
        {{0.3, -0.2, 2.0}, 20 * kDegToRad, -25 * kDegToRad, 30 * kDegToRad},
        {{-0.5, 0.3, 2.0}, -30 * kDegToRad, 10 * kDegToRad, 120 * kDegToRad},
        {{0.1, 0.4, 2.0}, 0.0, 40 * kDegToRad, -90 * kDegToRad},
    };
    std::vector<TagDetection> found;
    for (const PoseCase& c : cases) {
        scene.tag_to_camera = test::tag_pose(c.position, c.roll, c.pitch, c.yaw);
        const test::RenderedImage image = test::render_tag_scene(scene);
        ASSERT_EQ(detector.detect(image.view(), scene.intrinsics, found), 1u)
            << "at " << c.position.transpose();
        EXPECT_EQ(found[0].tag_id, 7);
        EXPECT_LT((found[0].position - c.position).norm(), 0.01) << found[0].position.transpose();
        const Eigen::Quaterniond truth(scene.tag_to_camera.linear());
        EXPECT_LT(truth.angularDistance(found[0].orientation), 3.0 * kDegToRad);
    }
    EXPECT_EQ(detector.counters().frames, 4u);
    EXPECT_EQ(detector.counters().detections, 4u);
}

TEST(AprilTagDetector, TagSizeScalesDistance) {
    // The same image read with a tag configured twice as large is twice as far away.
    AprilTagConfig config;
    config.tag_size_m = 0.32;
    AprilTagDetector detector(config);
    test::TagScene scene;
    scene.tag_size_m = 0.16;
    scene.tag_to_camera = test::tag_pose({0.1, 0.0, 1.5}, 0.0, 0.0, 0.0);
    std::vector<TagDetection> found;
    ASSERT_EQ(detector.detect(test::render_tag_scene(scene).view(), scene.intrinsics, found), 1u);
    EXPECT_NEAR(found[0].position.z(), 3.0, 0.02);
}

TEST(AprilTagDetector, NoTagGivesNoDetection) {
    AprilTagDetector detector(AprilTagConfig{});
    test::TagScene scene;
    scene.draw_tag = false;
    std::vector<TagDetection> found;
    EXPECT_EQ(detector.detect(test::render_tag_scene(scene).view(), scene.intrinsics, found), 0u);
}

TEST(AprilTagDetector, HalfCoveredTagGivesNoDetection) {
    AprilTagDetector detector(AprilTagConfig{});
    test::TagScene scene;
    scene.tag_to_camera = test::tag_pose({0.0, 0.0, 1.5}, 0.0, 10 * kDegToRad, 0.0);
    std::vector<TagDetection> found;
    ASSERT_EQ(detector.detect(test::render_tag_scene(scene).view(), scene.intrinsics, found), 1u)
        << "the uncovered tag must be seen, or the test proves nothing";
    scene.cover_left_half = true;
    EXPECT_EQ(detector.detect(test::render_tag_scene(scene).view(), scene.intrinsics, found), 0u);
}

TEST(AprilTagDetector, BadImageOrIntrinsicsAreCountedNotDetected) {
    AprilTagDetector detector(AprilTagConfig{});
    test::TagScene scene;
    scene.tag_to_camera = test::tag_pose({0.0, 0.0, 1.5}, 0.0, 0.0, 0.0);
    const test::RenderedImage image = test::render_tag_scene(scene);
    std::vector<TagDetection> found;
    map::PinholeIntrinsics bad = scene.intrinsics;
    bad.fx = std::nan("");
    EXPECT_EQ(detector.detect(image.view(), bad, found), 0u);
    GreyImage no_pixels = image.view();
    no_pixels.pixels = nullptr;
    EXPECT_EQ(detector.detect(no_pixels, scene.intrinsics, found), 0u);
    EXPECT_EQ(detector.counters().bad_frames, 2u);
}

TEST(AprilTagConfig, ValidateNamesTheBadField) {
    AprilTagConfig config;
    EXPECT_TRUE(config.validate().empty());
    config.decimation = 0.5;
    EXPECT_NE(config.validate().find("decimation"), std::string::npos);
    config = AprilTagConfig{};
    config.tag_size_m = 0.0;
    EXPECT_NE(config.validate().find("tag size"), std::string::npos);
}

}  // namespace
}  // namespace kestrel::camera
