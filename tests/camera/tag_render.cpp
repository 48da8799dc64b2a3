#include "tag_render.hpp"

#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>

#include <algorithm>
#include <cmath>

namespace kestrel::camera::test {
namespace {

// The tag's cells (total_width^2, 0 = black, 1 = white), built from the family definition: a
// white outer margin, a black border ring, and the code bits (most significant first) at
// (bit_x, bit_y) counted from the black border's corner.
std::vector<std::uint8_t> tag_cells(const apriltag_family_t& family, int tag_id) {
    const int n = family.total_width;
    std::vector<std::uint8_t> cells(static_cast<std::size_t>(n * n), 0);
    const int margin = (n - family.width_at_border) / 2;
    for (int r = 0; r < n; ++r) {
        for (int c = 0; c < n; ++c) {
            const bool outside_border =
                r < margin || c < margin || r >= n - margin || c >= n - margin;
            if (outside_border) cells[static_cast<std::size_t>(r * n + c)] = 1;
        }
    }
    const std::uint64_t code = family.codes[tag_id];
    for (std::uint32_t i = 0; i < family.nbits; ++i) {
        if ((code >> (family.nbits - i - 1)) & 1u) {
            const int r = static_cast<int>(family.bit_y[i]) + margin;
            const int c = static_cast<int>(family.bit_x[i]) + margin;
            cells[static_cast<std::size_t>(r * n + c)] = 1;
        }
    }
    return cells;
}

}  // namespace

Eigen::Isometry3d tag_pose(const Eigen::Vector3d& position, double roll, double pitch, double yaw) {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                     Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                     Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                        .toRotationMatrix();
    pose.translation() = position;
    return pose;
}

RenderedImage render_tag_scene(const TagScene& scene) {
    RenderedImage image;
    image.width = scene.width;
    image.height = scene.height;
    image.pixels.assign(static_cast<std::size_t>(scene.width * scene.height), scene.background);
    if (!scene.draw_tag) return image;

    apriltag_family_t* family = tag36h11_create();
    const std::vector<std::uint8_t> cells = tag_cells(*family, scene.tag_id);
    const int n = family->total_width;
    const double cell = scene.tag_size_m / family->width_at_border;
    tag36h11_destroy(family);
    const double half_extent = 0.5 * n * cell;  // margin included

    // H maps tag-plane points (x, y, 1) to homogeneous pixels.
    Eigen::Matrix3d k;
    k << scene.intrinsics.fx, 0.0, scene.intrinsics.cx, 0.0, scene.intrinsics.fy,
        scene.intrinsics.cy, 0.0, 0.0, 1.0;
    Eigen::Matrix3d plane;
    plane.col(0) = scene.tag_to_camera.linear().col(0);
    plane.col(1) = scene.tag_to_camera.linear().col(1);
    plane.col(2) = scene.tag_to_camera.translation();
    const Eigen::Matrix3d h = k * plane;
    const Eigen::Matrix3d h_inv = h.inverse();

    // Only the tag's projected bounding box needs sampling.
    double u_min = scene.width, u_max = 0.0, v_min = scene.height, v_max = 0.0;
    for (int corner = 0; corner < 4; ++corner) {
        const Eigen::Vector3d p =
            h * Eigen::Vector3d((corner & 1) ? half_extent : -half_extent,
                                (corner & 2) ? half_extent : -half_extent, 1.0);
        if (p.z() <= 0.0) return image;  // behind the camera: not drawn
        u_min = std::min(u_min, p.x() / p.z());
        u_max = std::max(u_max, p.x() / p.z());
        v_min = std::min(v_min, p.y() / p.z());
        v_max = std::max(v_max, p.y() / p.z());
    }
    const int c0 = std::max(0, static_cast<int>(std::floor(u_min)) - 1);
    const int c1 = std::min(scene.width - 1, static_cast<int>(std::ceil(u_max)) + 1);
    const int r0 = std::max(0, static_cast<int>(std::floor(v_min)) - 1);
    const int r1 = std::min(scene.height - 1, static_cast<int>(std::ceil(v_max)) + 1);

    const int s = std::max(1, scene.supersample);
    for (int row = r0; row <= r1; ++row) {
        for (int col = c0; col <= c1; ++col) {
            int sum = 0;
            for (int sy = 0; sy < s; ++sy) {
                for (int sx = 0; sx < s; ++sx) {
                    // Pixel (col, row) covers [col - 0.5, col + 0.5) around its centre.
                    const double u = col - 0.5 + (sx + 0.5) / s;
                    const double v = row - 0.5 + (sy + 0.5) / s;
                    const Eigen::Vector3d q = h_inv * Eigen::Vector3d(u, v, 1.0);
                    const double x = q.x() / q.z();
                    const double y = q.y() / q.z();
                    int value = scene.background;
                    const int cx = static_cast<int>(std::floor((x + half_extent) / cell));
                    const int cy = static_cast<int>(std::floor((y + half_extent) / cell));
                    if (cx >= 0 && cy >= 0 && cx < n && cy < n) {
                        value = cells[static_cast<std::size_t>(cy * n + cx)] ? 255 : 0;
                        if (scene.cover_left_half && x < 0.0) value = scene.background;
                    }
                    sum += value;
                }
            }
            image.pixels[static_cast<std::size_t>(row * scene.width + col)] =
                static_cast<std::uint8_t>((sum + s * s / 2) / (s * s));
        }
    }
    return image;
}

}  // namespace kestrel::camera::test
