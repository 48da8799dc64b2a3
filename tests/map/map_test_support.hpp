// Helpers for the map tests: small map instantiations, a forward-looking depth camera and a
// ray-traced depth renderer of box worlds.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include "map/rolling_map.hpp"

namespace kestrel::map::test {

// 6.4 x 6.4 x 3.2 m at 0.1 m: big enough for 4.5 m rays from the middle, small enough to be fast.
using SmallMap = RollingMap<64, 32, 20000>;
using TinyMap = RollingMap<16, 8, 4000>;

template <typename Map>
std::unique_ptr<Map> make_map(const MapConfig& config,
                              const Eigen::Vector3d& takeoff = Eigen::Vector3d(0.05, 0.05, 1.0)) {
    auto map = std::make_unique<Map>();
    EXPECT_EQ(map->init(config, takeoff), Status::kOk);
    return map;
}

// The optical frame (z forward, x right, y down) of a camera looking along the body's x axis.
inline Eigen::Isometry3d forward_camera() {
    Eigen::Matrix3d r;
    r << 0, 0, 1, -1, 0, 0, 0, -1, 0;
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = r;
    return t;
}

inline PinholeIntrinsics small_intrinsics() { return PinholeIntrinsics{40.0, 40.0, 31.5, 23.5}; }

inline BodyPose pose_at(const Eigen::Vector3d& p, double yaw = 0.0) {
    BodyPose pose;
    pose.position = p;
    pose.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
    return pose;
}

// Depth (mm) of the nearest box along each pixel's ray; 0 where nothing is hit within 20 m.
inline std::vector<std::uint16_t> render_depth(const std::vector<Eigen::AlignedBox3d>& boxes,
                                               const Eigen::Isometry3d& camera_to_world,
                                               const PinholeIntrinsics& k, int width, int height) {
    std::vector<std::uint16_t> depth(static_cast<std::size_t>(width * height), 0);
    const Eigen::Vector3d o = camera_to_world.translation();
    for (int v = 0; v < height; ++v) {
        for (int u = 0; u < width; ++u) {
            const Eigen::Vector3d ray_cam((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
            const Eigen::Vector3d d = camera_to_world.linear() * ray_cam;  // z_cam = 1 per unit t
            double best = 20.0;
            for (const auto& box : boxes) {
                double t0 = 0.0, t1 = best;
                for (int i = 0; i < 3; ++i) {
                    if (std::fabs(d[i]) < 1e-12) {
                        if (o[i] < box.min()[i] || o[i] > box.max()[i]) t0 = INFINITY;
                        continue;
                    }
                    double a = (box.min()[i] - o[i]) / d[i];
                    double b = (box.max()[i] - o[i]) / d[i];
                    if (a > b) std::swap(a, b);
                    t0 = std::max(t0, a);
                    t1 = std::min(t1, b);
                }
                if (t0 <= t1 && t0 < best) best = t0;
            }
            if (best < 20.0)
                depth[static_cast<std::size_t>(v * width + u)] =
                    static_cast<std::uint16_t>(std::lround(best * 1000.0));
        }
    }
    return depth;
}

inline DepthFrame make_frame(const std::vector<std::uint16_t>& depth, int width, int height,
                             const BodyPose& body, double t_seconds) {
    DepthFrame f;
    f.stamp = Timestamp::from_seconds(t_seconds);
    f.width = width;
    f.height = height;
    f.depth_mm = depth.data();
    f.intrinsics = small_intrinsics();
    f.camera_to_body = forward_camera();
    f.body = body;
    return f;
}

inline Eigen::Isometry3d camera_to_world(const BodyPose& body) {
    return Eigen::Translation3d(body.position) * body.orientation * forward_camera();
}

}  // namespace kestrel::map::test
