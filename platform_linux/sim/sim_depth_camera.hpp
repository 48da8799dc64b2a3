// The simulated forward depth camera: renders 16-bit depth images (mm, optical z) by casting
// one analytic ray per pixel the mapper reads (every pixel_skip-th pixel in u and v, from 0, as
// core/map reads them; the others stay 0 = invalid) against the obstacles, the ground
// (z = bounds_min.z) and the target as a person-sized vertical cylinder. Frames are rendered by
// DepthRaster (per-column obstacle lists, see depth_raster.hpp); render_per_ray is the slow
// reference it matches (one CollisionChecker::cast_ray grid walk per ray).
//
// Readings follow what the map expects of a real camera (core/map/rolling_map_integrate_impl.hpp):
// 0 is invalid and ignored, a reading beyond max range clears the ray up to max range, one
// nearer than min range is dropped. A surface within [min, max] range gives its depth; a
// surface nearer than min range gives 0 (a stereo camera's blind zone); where nothing is met
// within max range the camera writes `no_return_depth_m` (default just past max range), as a
// camera facing distant background would, so the map learns that space is free - the
// simulated arena has no background to return a far reading. Set it to 0 to model the sky as
// no return (free space in view is then never cleared).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <vector>

#include "base/time.hpp"
#include "hal/depth_camera.hpp"
#include "map/map_frames.hpp"
#include "platform_linux/sim/collision.hpp"
#include "platform_linux/sim/depth_raster.hpp"
#include "platform_linux/sim/world.hpp"

namespace kestrel::sim {

struct SimDepthCameraConfig {
    int width = 640;
    int height = 480;
    map::PinholeIntrinsics intrinsics{385.3, 385.3, 319.4, 241.1};
    double min_range_m = 0.2;
    double max_range_m = 4.5;
    double no_return_depth_m = 5.0;  // written where nothing is within max range; 0 = invalid
    double rate_hz = 30.0;
    Duration latency = Duration::from_us(0);  // exposure -> poll(); below one frame period
    int pixel_skip = 2;                       // = the map's map_pixel_skip
    // Optical frame (z forward, x right, y down) -> body FLU; default: looking along body x.
    Eigen::Isometry3d camera_to_body = default_camera_to_body();
    bool render_target = true;
    double target_radius_m = 0.25;
    double target_height_m = 1.8;
    // True: the person stands on the ground (z from ground to ground + height) whatever the
    // target position's height; false: the cylinder is centred on the target position.
    bool target_on_ground = true;

    static Eigen::Isometry3d default_camera_to_body();
};

struct SimDepthCameraCounters {
    std::uint64_t frames = 0;
    std::uint64_t rays = 0;
    std::uint64_t hits_obstacle = 0;
    std::uint64_t hits_ground = 0;
    std::uint64_t hits_target = 0;
    std::uint64_t too_near = 0;
    std::uint64_t no_return = 0;
    std::uint64_t rejected_updates = 0;  // time going backwards or a non-finite pose
};

class SimDepthCamera final : public hal::DepthCamera {
  public:
    // `world` must outlive the camera.
    SimDepthCamera(const World& world, const SimDepthCameraConfig& config);

    // Advances to `now`: renders a frame stamped `now` if one is due (vehicle pose and target
    // position at `now`) and releases frames whose latency has passed. Returns whether it
    // rendered.
    bool update(Timestamp now, const map::BodyPose& vehicle, const Eigen::Vector3d& target);

    // Renders one image into `depth_mm` (width * height, row-major); only pixels on the skip
    // grid are written. `target` may be null (no target in view).
    void render(const map::BodyPose& vehicle, const Eigen::Vector3d* target,
                std::uint16_t* depth_mm);
    // The same image and counters from the reference renderer: one grid walk per ray, several
    // times slower (for tests and benchmarks).
    void render_per_ray(const map::BodyPose& vehicle, const Eigen::Vector3d* target,
                        std::uint16_t* depth_mm);

    bool poll(map::DepthFrame& out) override;
    Eigen::Isometry3d extrinsic() const override { return config_.camera_to_body; }

    const SimDepthCameraConfig& config() const { return config_; }
    const SimDepthCameraCounters& counters() const { return counters_; }

  private:
    struct Buffer {
        std::vector<std::uint16_t> depth;
        Timestamp stamp;
        bool full = false;
    };

    DepthRays frame_rays(const map::BodyPose& vehicle, const Eigen::Vector3d* target) const;
    void count(const DepthRayCounts& counts);

    SimDepthCameraConfig config_;
    CollisionChecker collision_;
    DepthRaster raster_;
    double ground_z_ = 0.0;
    double top_z_ = 0.0;  // highest obstacle top
    Duration period_;
    bool started_ = false;
    Timestamp last_update_;
    Timestamp next_exposure_;
    // Three images: the one poll() handed out (valid until the next poll), the newest released
    // one, and the one waiting for its latency.
    std::array<Buffer, 3> buffers_;
    int delivered_ = 0;
    int ready_ = 1;
    int pending_ = 2;
    SimDepthCameraCounters counters_;
};

}  // namespace kestrel::sim
