#include "map/target_mask.hpp"

#include <algorithm>
#include <cmath>

namespace kestrel::map {

namespace {
constexpr double kMinDepth = 1e-3;  // corners nearer the image plane do not project
}  // namespace

Eigen::AlignedBox3d target_box(const TargetMask& target, double margin) {
    const double half_width = target.radius + margin;
    const Eigen::Vector3d half(half_width, half_width, 0.5 * target.height + margin);
    return Eigen::AlignedBox3d(target.center - half, target.center + half);
}

bool on_target(const TargetMask& target, double margin, const Eigen::Vector3d& p) {
    const double reach = target.radius + margin;
    const double half_height = 0.5 * target.height + margin;
    return (p - target.center).head<2>().squaredNorm() <= reach * reach &&
           std::fabs(p.z() - target.center.z()) <= half_height;
}

double segment_box_entry(const Eigen::AlignedBox3d& box, const Eigen::Vector3d& origin,
                         const Eigen::Vector3d& delta) {
    double enter = 0.0;
    double leave = 1.0;
    for (int i = 0; i < 3; ++i) {
        const double lo = box.min()[i] - origin[i];
        const double hi = box.max()[i] - origin[i];
        if (std::fabs(delta[i]) < 1e-12) {  // parallel to this slab: inside it or never
            if (lo > 0.0 || hi < 0.0) return -1.0;
            continue;
        }
        const double a = lo / delta[i];
        const double b = hi / delta[i];
        enter = std::max(enter, std::min(a, b));
        leave = std::min(leave, std::max(a, b));
    }
    return enter <= leave ? enter : -1.0;
}

ImageMask project_target_mask(const TargetMask& target, double margin,
                              const Eigen::Isometry3d& camera_to_world,
                              const PinholeIntrinsics& intrinsics, int width, int height) {
    ImageMask mask;
    if (!target.enabled) return mask;
    const Eigen::AlignedBox3d box = target_box(target, margin);
    const Eigen::Isometry3d world_to_camera = camera_to_world.inverse(Eigen::Isometry);
    int behind = 0;
    double u_min = INFINITY, u_max = -INFINITY, v_min = INFINITY, v_max = -INFINITY;
    double z_min = INFINITY, z_max = -INFINITY;
    for (int i = 0; i < 8; ++i) {
        const Eigen::Vector3d corner =
            world_to_camera * box.corner(static_cast<Eigen::AlignedBox3d::CornerType>(i));
        if (corner.z() <= kMinDepth) {
            ++behind;
            continue;
        }
        const double u = intrinsics.fx * corner.x() / corner.z() + intrinsics.cx;
        const double v = intrinsics.fy * corner.y() / corner.z() + intrinsics.cy;
        u_min = std::min(u_min, u);
        u_max = std::max(u_max, u);
        v_min = std::min(v_min, v);
        v_max = std::max(v_max, v);
        z_min = std::min(z_min, corner.z());
        z_max = std::max(z_max, corner.z());
    }
    if (behind == 8) return mask;
    mask.active = true;
    if (behind > 0) {
        mask.u_min = 0.0;
        mask.u_max = static_cast<double>(width);
        mask.v_min = 0.0;
        mask.v_max = static_cast<double>(height);
        mask.depth_min = 0.0;
        mask.depth_max = z_max;
        return mask;
    }
    mask.u_min = u_min;
    mask.u_max = u_max;
    mask.v_min = v_min;
    mask.v_max = v_max;
    mask.depth_min = z_min;
    mask.depth_max = z_max;
    return mask;
}

}  // namespace kestrel::map
