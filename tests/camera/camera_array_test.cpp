// The camera array end to end without hardware: rendered tag images go through synthetic
// frame sources, the worker threads and the SPSC queues, and come out of poll() in the body
// frame through the camera's extrinsic.
#include "platform_linux/camera/camera_array.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "alloc_guard.hpp"
#include "base/static_vector.hpp"
#include "math/constants.hpp"
#include "platform_linux/camera/synthetic_frame_source.hpp"
#include "tag_render.hpp"

namespace kestrel::camera {
namespace {

using kestrel::math::kDegToRad;

// Optical frame (z forward, x right, y down) of a camera looking along body x rotated by
// `yaw` about body z (FLU), at `position` in the body frame.
Eigen::Isometry3d optical_to_body(double yaw, const Eigen::Vector3d& position) {
    Eigen::Matrix3d forward_camera;  // columns: optical x, y, z in body FLU for yaw 0
    forward_camera.col(0) = -Eigen::Vector3d::UnitY();
    forward_camera.col(1) = -Eigen::Vector3d::UnitZ();
    forward_camera.col(2) = Eigen::Vector3d::UnitX();
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() =
        Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * forward_camera;
    pose.translation() = position;
    return pose;
}

// Waits (bounded) until every replay ended and was drained by `poll`.
template <typename PollFn>
void drain_until_ended(const CameraArray& cameras, PollFn&& poll) {
    for (int i = 0; i < 2000 && !cameras.all_ended(); ++i) {
        poll();
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    poll();
}

TEST(CameraArray, DetectionInCameraTwoMapsToTheRightBodyPointThreaded) {
    const double yaws[3] = {60 * kDegToRad, 0.0, -60 * kDegToRad};
    CameraArrayConfig config;
    config.detector.tag_size_m = 0.16;
    config.target_tag_id = 3;
    CameraArray cameras(config);
    test::TagScene scene;
    scene.tag_id = 3;
    scene.tag_size_m = 0.16;

    // The tag 2 m ahead of camera 2 (yawed -60 deg, to the right), facing it.
    const Eigen::Isometry3d cam2_to_body = optical_to_body(yaws[2], {0.05, -0.03, 0.1});
    scene.tag_to_camera = test::tag_pose({0.2, -0.1, 2.0}, 0.0, 15 * kDegToRad, 0.0);
    const Eigen::Vector3d body_truth = cam2_to_body * scene.tag_to_camera.translation();
    const test::RenderedImage with_tag = test::render_tag_scene(scene);
    scene.draw_tag = false;
    const test::RenderedImage empty = test::render_tag_scene(scene);

    for (std::uint8_t id = 0; id < 3; ++id) {
        CameraSetup setup;
        setup.id = id;
        setup.intrinsics = scene.intrinsics;
        setup.camera_to_body = id == 2 ? cam2_to_body : optical_to_body(yaws[id], {0.05, 0, 0.1});
        auto source = std::make_unique<SyntheticFrameSource>();
        for (int f = 0; f < 3; ++f) {
            source->add_frame(id == 2 ? with_tag.view() : empty.view(),
                              Timestamp::from_us(1000000 + 33000 * f));
        }
        ASSERT_TRUE(cameras.add_camera(setup, std::move(source))) << cameras.error();
    }
    ASSERT_TRUE(cameras.start()) << cameras.error();

    StaticVector<hal::TargetDetection, 8> out;
    std::size_t polled = 0;
    drain_until_ended(cameras, [&] {
        kestrel::test::NoHeapScope guard("CameraArray::poll");
        polled += cameras.poll(out);
    });
    cameras.stop();
    ASSERT_EQ(polled, 3u);
    ASSERT_EQ(out.size(), 3u);
    for (std::size_t i = 0; i < out.size(); ++i) {
        const hal::TargetDetection& d = out[i];
        EXPECT_EQ(d.camera_id, 2);
        EXPECT_EQ(d.tag_id, 3);
        EXPECT_EQ(d.stamp.us(), 1000000 + 33000 * static_cast<std::int64_t>(i));
        const Result<Eigen::Isometry3d> extrinsic = cameras.extrinsic(d.camera_id);
        ASSERT_TRUE(extrinsic.ok());
        const Eigen::Vector3d body = extrinsic.value() * d.position;
        EXPECT_LT((body - body_truth).norm(), 0.01) << body.transpose();
    }
    EXPECT_EQ(cameras.counters(2).frames, 3u);
    EXPECT_EQ(cameras.counters(2).detections, 3u);
    EXPECT_EQ(cameras.counters(0).frames, 3u);
    EXPECT_EQ(cameras.counters(0).detections, 0u);
    EXPECT_EQ(cameras.extrinsic(7).status(), Status::kNotFound);
}

TEST(CameraArray, FullQueueDropsAreCountedAndPollRespectsCapacityThreaded) {
    CameraArrayConfig config;
    CameraArray cameras(config);
    test::TagScene scene;
    scene.tag_to_camera = test::tag_pose({0.0, 0.0, 1.5}, 0.0, 0.0, 0.0);
    const test::RenderedImage image = test::render_tag_scene(scene);
    auto source = std::make_unique<SyntheticFrameSource>();
    const int frames = static_cast<int>(CameraArray::kQueueCapacity) + 6;
    for (int f = 0; f < frames; ++f) source->add_frame(image.view(), Timestamp::from_us(f + 1));
    CameraSetup setup;
    setup.intrinsics = scene.intrinsics;
    ASSERT_TRUE(cameras.add_camera(setup, std::move(source)));
    ASSERT_TRUE(cameras.start());
    for (int i = 0; i < 5000 && !cameras.counters(0).ended; ++i) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    ASSERT_TRUE(cameras.counters(0).ended);
    EXPECT_EQ(cameras.counters(0).queue_dropped, 6u);
    StaticVector<hal::TargetDetection, 10> small;
    EXPECT_EQ(cameras.poll(small), 10u);  // only the free space is filled
    EXPECT_EQ(small[0].stamp.us(), 1);    // oldest first
    small.clear();
    std::size_t rest = 0;
    while (std::size_t n = cameras.poll(small)) {
        rest += n;
        small.clear();
    }
    EXPECT_EQ(rest, CameraArray::kQueueCapacity - 10);
}

TEST(CameraArray, ConfigurationErrorsAreRefusedWithAReason) {
    CameraArray cameras(CameraArrayConfig{});
    CameraSetup setup;
    setup.intrinsics = {500, 500, 320, 240};
    const std::uint8_t pixel = 0;
    auto make_source = [&] {
        auto source = std::make_unique<SyntheticFrameSource>();
        source->add_frame(GreyImage{1, 1, 1, &pixel}, Timestamp::from_us(1));
        return source;
    };
    CameraSetup no_focal = setup;
    no_focal.intrinsics.fx = 0.0;
    EXPECT_FALSE(cameras.add_camera(no_focal, make_source()));
    EXPECT_NE(cameras.error().find("intrinsics"), std::string::npos);
    CameraSetup skewed = setup;
    skewed.camera_to_body.linear() << 1, 0.2, 0, 0, 1, 0, 0, 0, 1;
    EXPECT_FALSE(cameras.add_camera(skewed, make_source()));
    EXPECT_NE(cameras.error().find("rigid"), std::string::npos);
    for (std::uint8_t id = 0; id < 3; ++id) {
        setup.id = id;
        EXPECT_TRUE(cameras.add_camera(setup, make_source()));
    }
    EXPECT_FALSE(cameras.add_camera(setup, make_source()));  // a fourth
    EXPECT_NE(cameras.error().find("at most 3"), std::string::npos);
}

TEST(CameraArray, StartFailsOnAMissingDeviceNamingTheCamera) {
    CameraArray cameras(CameraArrayConfig{});
    CameraSetup setup;
    setup.id = 1;
    setup.intrinsics = {500, 500, 320, 240};
    ASSERT_TRUE(cameras.add_camera(setup, std::make_unique<SyntheticFrameSource>()));
    EXPECT_FALSE(cameras.start());
    EXPECT_NE(cameras.error().find("camera 1"), std::string::npos) << cameras.error();
}

}  // namespace
}  // namespace kestrel::camera
