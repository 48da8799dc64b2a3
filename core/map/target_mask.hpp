// Leaving the tracked target out of the map. The target's predicted box (grown by a margin) is
// projected into the depth image; a pixel is masked when it falls inside the projected
// rectangle, its depth lies within the box's depth span (both quick rejects) AND its ray enters
// the box before the reading, so obstacles in front of the person, beside it and background
// behind it are still integrated. A masked reading only clears space up to where its ray enters
// the box (RollingMap::integrate).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "map/map_frames.hpp"

namespace kestrel::map {

// The target's box in the world: half width radius + margin, height + 2 margin.
Eigen::AlignedBox3d target_box(const TargetMask& target, double margin);

// Whether `p` lies on the target: within radius + margin of its vertical axis and its height
// grown by the margin (the mask of map_target_mask_endpoints).
bool on_target(const TargetMask& target, double margin, const Eigen::Vector3d& p);

// Where the segment origin + s delta (s in [0, 1]) first meets `box`: that s, 0 when `origin`
// is inside, negative when the segment misses the box.
double segment_box_entry(const Eigen::AlignedBox3d& box, const Eigen::Vector3d& origin,
                         const Eigen::Vector3d& delta);

struct ImageMask {
    bool active = false;
    double u_min = 0.0, u_max = -1.0;          // pixel columns, inclusive
    double v_min = 0.0, v_max = -1.0;          // pixel rows, inclusive
    double depth_min = 0.0, depth_max = -1.0;  // metres along the optical axis
    bool contains(double u, double v, double depth) const {
        return active && u >= u_min && u <= u_max && v >= v_min && v <= v_max &&
               depth >= depth_min && depth <= depth_max;
    }
};

// When the box straddles the image plane (the target at the camera) every pixel nearer than
// the box's far side is masked; when it is entirely behind the camera nothing is.
ImageMask project_target_mask(const TargetMask& target, double margin,
                              const Eigen::Isometry3d& camera_to_world,
                              const PinholeIntrinsics& intrinsics, int width, int height);

}  // namespace kestrel::map
