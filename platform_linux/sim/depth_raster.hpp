// Depth-image ray casting for the simulated depth camera, in two equivalent forms:
//
// - render_depth_per_ray: the reference. Every ray walks the collision checker's cell grid
//   (CollisionChecker::cast_ray). Simple and obviously right, but ~5.6 ms of CPU for a
//   320 x 240 ray frame in the default forest (DepthRaster: ~1.1 ms).
// - DepthRaster: the fast form, equal to the reference up to floating-point noise. Every
//   obstacle is a vertical prism, so whether a ray can meet it depends on the ray's horizontal
//   direction only. Per frame it gathers the obstacles within max range (from the world's bucket
//   grid), sorted by horizontal distance; per pixel column it keeps those whose footprint's
//   azimuth interval overlaps the azimuths the column's rays span (a wedge: one azimuth for a
//   level camera, an interval for a tilted one); each ray then tests only its column's list,
//   nearest first, and stops once the next candidate lies farther than its nearest hit.
//
// Both write depth in mm (optical z) into every pixel_skip-th pixel in u and v, from 0, with the
// readings described in sim_depth_camera.hpp, and count what each ray met.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "map/map_frames.hpp"
#include "platform_linux/sim/collision.hpp"
#include "platform_linux/sim/world.hpp"

namespace kestrel::sim {

// One frame's rays and what they are cast against besides the obstacles.
struct DepthRays {
    Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // optical frame -> world
    Eigen::Vector3d origin = Eigen::Vector3d::Zero();
    map::PinholeIntrinsics intrinsics;
    int width = 0;
    int height = 0;
    int pixel_skip = 1;
    double min_range_m = 0.0;
    double max_range_m = 0.0;
    std::uint16_t no_return_mm = 0;  // written where nothing is met within max range
    double ground_z = 0.0;
    double top_z = 0.0;  // highest obstacle top (-inf without obstacles)
    bool with_target = false;
    Eigen::Vector2d target_xy = Eigen::Vector2d::Zero();  // a vertical cylinder
    double target_radius_m = 0.0;
    double target_z_min = 0.0;
    double target_z_max = 0.0;
};

// What the rays met (added to, never reset).
struct DepthRayCounts {
    std::uint64_t rays = 0;
    std::uint64_t hits_obstacle = 0;
    std::uint64_t hits_ground = 0;
    std::uint64_t hits_target = 0;
    std::uint64_t too_near = 0;
    std::uint64_t no_return = 0;
};

// The reference renderer: one grid walk per ray through `collision` (which must index the
// world the rays are cast into).
void render_depth_per_ray(const DepthRays& rays, const CollisionChecker& collision,
                          DepthRayCounts* counts, std::uint16_t* depth_mm);

// The fast renderer. Holds per-frame scratch sized once for the world (which must outlive
// it); a frame allocates only for a new camera model (the per-pixel range table) or while its
// column lists outgrow every earlier frame's.
class DepthRaster {
  public:
    explicit DepthRaster(const World& world);

    void render(const DepthRays& rays, DepthRayCounts* counts, std::uint16_t* depth_mm);

    // Work of the last frame: obstacles within range, and column-list entries over all columns.
    int last_frame_candidates() const { return static_cast<int>(near_.size()); }
    std::size_t last_frame_column_entries() const { return column_items_.size(); }

  private:
    struct Candidate {  // an obstacle within range, as seen from the camera
        Eigen::Vector3d box_min;
        Eigen::Vector3d box_max;
        Eigen::Vector2d center;
        double radius = 0.0;  // cylinders
        bool cylinder = false;
        bool all_azimuths = false;  // the camera stands on (or at) its footprint
        double distance = 0.0;      // horizontal distance from the camera to the footprint
        double azimuth = 0.0;       // direction of the footprint's centre
        double half_width = 0.0;    // the footprint spans azimuth +- half_width
    };
    struct PixelRange {                // per rendered pixel, fixed by the intrinsics
        double range_per_depth = 1.0;  // range along the ray per metre of optical depth
        double t_max = 0.0;            // optical depth at max range
    };
    struct Wedge {  // azimuths a set of horizontal directions spans
        bool all = false;
        double azimuth = 0.0;
        double half_width = 0.0;
    };

    void gather_candidates(const DepthRays& rays);
    Wedge column_wedge(const DepthRays& rays, double a) const;
    // Row-major over the rendered pixels; recomputed when the camera model changes.
    const PixelRange* pixel_ranges(const DepthRays& rays, std::size_t columns);
    static bool overlaps(const Wedge& wedge, bool all, double azimuth, double half_width);
    static void hit_candidate(const Candidate& e, const Eigen::Vector3d& origin,
                              const Eigen::Vector3d& dir, const Eigen::Vector3d& inv, double t_max,
                              double* best);

    const World& world_;
    std::vector<std::uint32_t> seen_;  // per obstacle: the frame that last gathered it
    std::uint32_t frame_ = 0;
    std::vector<Candidate> near_;              // this frame's candidates, nearest first
    std::vector<std::uint32_t> column_start_;  // CSR over pixel columns into column_items_
    std::vector<std::uint32_t> column_items_;  // indices into near_
    std::vector<std::uint8_t> column_target_;  // whether the column's rays can meet the target
    std::vector<double> column_a_;             // (u - cx) / fx per rendered column
    std::vector<PixelRange> ranges_;
    DepthRays ranges_for_;  // the camera model ranges_ holds
};

}  // namespace kestrel::sim
