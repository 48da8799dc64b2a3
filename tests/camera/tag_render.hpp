// Test support: renders a tag36h11 tag, as the library's own family data defines it (code bits,
// bit positions, black border, white margin), into a grey camera image seen from a known pose.
// The tag plane is mapped to the image by the plane homography H = K [r1 r2 t]; every pixel is
// supersampled through H^-1 so edges are anti-aliased like a real lens would blur them.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "map/map_frames.hpp"
#include "platform_linux/camera/grey_image.hpp"

namespace kestrel::camera::test {

struct TagScene {
    int width = 640;
    int height = 480;
    map::PinholeIntrinsics intrinsics{500.0, 500.0, 319.5, 239.5};
    int tag_id = 0;
    double tag_size_m = 0.16;  // black square edge, as AprilTagConfig::tag_size_m
    // Tag frame (AprilTag 3: x right, y down, z into the tag) -> camera optical frame.
    Eigen::Isometry3d tag_to_camera = Eigen::Isometry3d::Identity();
    bool draw_tag = true;
    bool cover_left_half = false;  // grey card over the tag's x < 0 half
    std::uint8_t background = 128;
    int supersample = 4;  // per axis
};

struct RenderedImage {
    int width = 0;
    int height = 0;
    std::vector<std::uint8_t> pixels;
    GreyImage view() const { return GreyImage{width, height, width, pixels.data()}; }
};

RenderedImage render_tag_scene(const TagScene& scene);

// An orientation from roll, pitch, yaw (rad) about the tag's x, y, z axes.
Eigen::Isometry3d tag_pose(const Eigen::Vector3d& position, double roll, double pitch, double yaw);

}  // namespace kestrel::camera::test
