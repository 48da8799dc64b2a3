// Leaving the tracked target out of the map. The target's predicted box (grown by a margin) is
// projected into the depth image; a pixel is masked when it falls inside the projected
// rectangle AND its depth lies within the box's depth span, so obstacles in front of the
// person and background behind it are still integrated. A masked reading only clears space up
// to the box's near side (RollingMap::integrate).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "map/map_frames.hpp"

namespace kestrel::map {

// The target's box in the world: half width radius + margin, height + 2 margin.
Eigen::AlignedBox3d target_box(const TargetMask& target, double margin);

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
