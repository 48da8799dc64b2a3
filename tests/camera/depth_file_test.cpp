#include "platform_linux/camera/depth_file.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <string>
#include <vector>

namespace kestrel::camera {
namespace {

std::string scratch_path(const char* name) {
    return "/tmp/kestrel_depth_" + std::to_string(::getpid()) + "_" + name + ".kdepth";
}

TEST(DepthFile, RoundTripKeepsHeaderFramesAndStamps) {
    const std::string path = scratch_path("round_trip");
    DepthFileHeader header;
    header.width = 5;
    header.height = 3;
    header.intrinsics = {200.5, 201.25, 2.0, 1.0};
    header.camera_to_body.linear() =
        Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
    header.camera_to_body.translation() = Eigen::Vector3d(0.1, -0.2, 0.05);
    // The second frame comes from a padded buffer (row stride 7).
    std::vector<std::uint16_t> first(15), padded(21, 0xBEEF);
    for (int i = 0; i < 15; ++i)
        first[static_cast<std::size_t>(i)] = static_cast<std::uint16_t>(1000 + 97 * i);
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 5; ++c)
            padded[static_cast<std::size_t>(r * 7 + c)] =
                static_cast<std::uint16_t>(65535 - r * 5 - c);
    }
    {
        DepthFileWriter writer;
        ASSERT_TRUE(writer.open(path, header)) << writer.error();
        ASSERT_TRUE(writer.write(Timestamp::from_us(123456), first.data()));
        ASSERT_TRUE(writer.write(Timestamp::from_us(156789), padded.data(), 7));
        ASSERT_TRUE(writer.close());
    }
    DepthFileSource source;
    ASSERT_TRUE(source.open(path)) << source.error();
    EXPECT_EQ(source.header().width, 5);
    EXPECT_EQ(source.header().height, 3);
    EXPECT_EQ(source.header().intrinsics.fy, 201.25);
    EXPECT_TRUE(source.extrinsic().isApprox(header.camera_to_body, 0.0));
    map::DepthFrame frame;
    ASSERT_TRUE(source.poll(frame));
    EXPECT_EQ(frame.stamp.us(), 123456);
    EXPECT_EQ(frame.width, 5);
    EXPECT_EQ(frame.intrinsics.fx, 200.5);
    for (int i = 0; i < 15; ++i) EXPECT_EQ(frame.depth_mm[i], first[static_cast<std::size_t>(i)]);
    ASSERT_TRUE(source.poll(frame));
    EXPECT_EQ(frame.stamp.us(), 156789);
    EXPECT_EQ(frame.depth_mm[0], 65535);
    EXPECT_EQ(frame.depth_mm[2 * frame.row_stride + 4], 65535 - 14);
    EXPECT_FALSE(source.poll(frame));
    EXPECT_TRUE(source.at_end());
    std::remove(path.c_str());
}

TEST(DepthFile, TruncatedLastFrameIsIgnored) {
    const std::string path = scratch_path("truncated");
    DepthFileHeader header;
    header.width = 4;
    header.height = 2;
    header.intrinsics = {100, 100, 1.5, 0.5};
    std::vector<std::uint16_t> depth(8, 1500);
    {
        DepthFileWriter writer;
        ASSERT_TRUE(writer.open(path, header));
        ASSERT_TRUE(writer.write(Timestamp::from_us(1), depth.data()));
        ASSERT_TRUE(writer.write(Timestamp::from_us(2), depth.data()));
    }
    ASSERT_EQ(::truncate(path.c_str(), 152 + (8 + 16) + 10), 0);
    DepthFileSource source;
    ASSERT_TRUE(source.open(path));
    map::DepthFrame frame;
    EXPECT_TRUE(source.poll(frame));
    EXPECT_FALSE(source.poll(frame));
    std::remove(path.c_str());
}

TEST(DepthFile, MissingOrForeignFileFailsWithAReason) {
    DepthFileSource source;
    EXPECT_FALSE(source.open("/tmp/kestrel_no_such_recording.kdepth"));
    EXPECT_NE(source.error().find("cannot open depth recording"), std::string::npos);
    const std::string path = scratch_path("foreign");
    std::FILE* f = std::fopen(path.c_str(), "wb");
    ASSERT_NE(f, nullptr);
    std::fputs(
        "P5 this is a PGM, not a depth recording, and long enough for a header......"
        "..........................................................................",
        f);
    std::fclose(f);
    EXPECT_FALSE(source.open(path));
    EXPECT_NE(source.error().find("not a Kestrel depth recording"), std::string::npos);
    map::DepthFrame frame;
    EXPECT_FALSE(source.poll(frame));
    std::remove(path.c_str());
}

}  // namespace
}  // namespace kestrel::camera
