// What can be tested of the capture sources without a device: pixel-format conversion, the
// error messages of a missing or wrong device, and the synthetic source.
#include <gtest/gtest.h>
#include <linux/videodev2.h>

#include <vector>

#include "platform_linux/camera/synthetic_frame_source.hpp"
#include "platform_linux/camera/v4l2_depth_camera.hpp"
#include "platform_linux/camera/v4l2_frame_source.hpp"

namespace kestrel::camera {
namespace {

TEST(PixelFormat, YuyvToGreyKeepsLumaAndHonoursStrides) {
    const int width = 4, height = 2, src_stride = 12, dst_stride = 6;  // padded rows
    std::vector<std::uint8_t> yuyv(static_cast<std::size_t>(src_stride * height), 0xEE);
    for (int r = 0; r < height; ++r) {
        for (int c = 0; c < width; ++c) {
            yuyv[static_cast<std::size_t>(r * src_stride + 2 * c)] =
                static_cast<std::uint8_t>(10 * r + c);                          // Y
            yuyv[static_cast<std::size_t>(r * src_stride + 2 * c + 1)] = 0x80;  // U or V
        }
    }
    std::vector<std::uint8_t> grey(static_cast<std::size_t>(dst_stride * height), 0x55);
    yuyv_to_grey(yuyv.data(), src_stride, width, height, grey.data(), dst_stride);
    for (int r = 0; r < height; ++r) {
        for (int c = 0; c < width; ++c) {
            EXPECT_EQ(grey[static_cast<std::size_t>(r * dst_stride + c)], 10 * r + c);
        }
        EXPECT_EQ(grey[static_cast<std::size_t>(r * dst_stride + width)], 0x55);  // padding kept
    }
}

TEST(PixelFormat, FourccNames) {
    EXPECT_EQ(fourcc_name(V4L2_PIX_FMT_GREY), "GREY");
    EXPECT_EQ(fourcc_name(V4L2_PIX_FMT_YUYV), "YUYV");
    EXPECT_EQ(fourcc_name(V4L2_PIX_FMT_Z16), "Z16 ");
}

TEST(V4l2FrameSource, MissingDeviceFailsWithAClearMessage) {
    V4l2CameraConfig config;
    config.device = "/dev/kestrel_no_such_camera";
    V4l2FrameSource source(config);
    EXPECT_FALSE(source.open());
    EXPECT_NE(source.error().find("/dev/kestrel_no_such_camera"), std::string::npos);
    EXPECT_NE(source.error().find("cannot open camera device"), std::string::npos);
    EXPECT_NE(source.error().find("No such file"), std::string::npos) << source.error();
    Frame frame;
    EXPECT_EQ(source.grab(frame, 0), CaptureStatus::kError);
}

TEST(V4l2FrameSource, NonCameraDeviceIsRefused) {
    V4l2CameraConfig config;
    config.device = "/dev/null";
    V4l2FrameSource source(config);
    EXPECT_FALSE(source.open());
    EXPECT_NE(source.error().find("not a V4L2 device"), std::string::npos) << source.error();
    config.device = "/tmp";
    V4l2FrameSource directory(config);
    EXPECT_FALSE(directory.open());
    EXPECT_NE(directory.error().find("not a device node"), std::string::npos);
}

TEST(V4l2DepthCamera, MissingDeviceFailsAndPollsNothing) {
    V4l2DepthConfig config;
    config.device = "/dev/kestrel_no_such_depth";
    V4l2DepthCamera camera(config);
    EXPECT_FALSE(camera.open());
    EXPECT_NE(camera.error().find("/dev/kestrel_no_such_depth"), std::string::npos);
    map::DepthFrame frame;
    EXPECT_FALSE(camera.poll(frame));
}

TEST(SyntheticFrameSource, ReplaysInOrderThenEndsOrLoops) {
    const std::uint8_t a[4] = {1, 2, 3, 4};
    const std::uint8_t b[4] = {5, 6, 7, 8};
    SyntheticFrameSource once;
    EXPECT_FALSE(once.open());  // nothing to replay
    once.add_frame(GreyImage{2, 2, 2, a}, Timestamp::from_us(100));
    once.add_frame(GreyImage{2, 2, 2, b}, Timestamp::from_us(200));
    ASSERT_TRUE(once.open());
    Frame frame;
    ASSERT_EQ(once.grab(frame, 0), CaptureStatus::kFrame);
    EXPECT_EQ(frame.stamp.us(), 100);
    EXPECT_EQ(frame.image.pixels[3], 4);
    ASSERT_EQ(once.grab(frame, 0), CaptureStatus::kFrame);
    EXPECT_EQ(frame.image.pixels[0], 5);
    EXPECT_EQ(once.grab(frame, 0), CaptureStatus::kEnd);

    SyntheticFrameSource looping(true);
    looping.add_frame(GreyImage{2, 2, 2, a}, Timestamp::from_us(100));
    looping.add_frame(GreyImage{2, 2, 2, b}, Timestamp::from_us(200));
    ASSERT_TRUE(looping.open());
    Timestamp last;
    for (int i = 0; i < 5; ++i) {
        ASSERT_EQ(looping.grab(frame, 0), CaptureStatus::kFrame);
        EXPECT_GT(frame.stamp, last);  // time keeps going forward across loops
        last = frame.stamp;
    }
}

}  // namespace
}  // namespace kestrel::camera
