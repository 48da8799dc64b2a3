// AprilTag 3 detection (Debian libapriltag, family tag36h11) with the library's pose estimate
// (estimate_tag_pose). libapriltag allocates on every frame and may run its own worker threads,
// so this class belongs to a camera thread, never to the core's fixed-rate loop.
//
// Frames: the camera optical frame is z forward, x right, y down. The tag frame is AprilTag 3's:
// origin at the tag centre, x right and y down as the tag is printed, z into the tag (so a tag
// facing the camera squarely and upright has the identity orientation).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "map/map_frames.hpp"
#include "platform_linux/camera/grey_image.hpp"

// libapriltag's C types, kept out of every includer.
struct apriltag_detector;
struct apriltag_family;

namespace kestrel::camera {

struct AprilTagConfig {
    double tag_size_m = 0.16;  // edge of the black square (not of the white margin)
    double decimation = 2.0;   // quad_decimate: quads found on a decimated image, refined full size
    int threads = 1;           // libapriltag worker threads
    double blur_sigma = 0.0;   // Gaussian blur before segmentation (0 = none)
    bool refine_edges = true;
    int max_hamming = 1;  // bit errors corrected (tag36h11 corrects up to 2; fewer = safer)
    double min_decision_margin = 20.0;  // weaker decodes are dropped as unreliable
    double max_pose_error = 1e-2;  // object-space error of estimate_tag_pose (m^2) above = drop

    // Empty when usable, else what is wrong.
    std::string validate() const;
};

struct TagDetection {
    std::uint16_t tag_id = 0;
    Eigen::Vector3d position = Eigen::Vector3d::Zero();  // tag centre in the camera optical frame
    Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // tag -> camera
    double decision_margin = 0.0;
    double pose_error = 0.0;
    int hamming = 0;
};

struct AprilTagCounters {
    std::uint64_t frames = 0;
    std::uint64_t bad_frames = 0;    // invalid image or intrinsics
    std::uint64_t detections = 0;    // returned
    std::uint64_t weak_dropped = 0;  // decision margin too low
    std::uint64_t pose_dropped = 0;  // pose error too high or not finite
};

class AprilTagDetector {
  public:
    // The configuration must validate (checked by the caller; an invalid one is clamped here).
    explicit AprilTagDetector(const AprilTagConfig& config);
    ~AprilTagDetector();
    AprilTagDetector(const AprilTagDetector&) = delete;
    AprilTagDetector& operator=(const AprilTagDetector&) = delete;

    // Detects tag36h11 tags in `image` and estimates their poses with `intrinsics`. Replaces the
    // contents of `out`; returns how many were found. A bad image or intrinsics gives none.
    std::size_t detect(const GreyImage& image, const map::PinholeIntrinsics& intrinsics,
                       std::vector<TagDetection>& out);

    const AprilTagConfig& config() const { return config_; }
    const AprilTagCounters& counters() const { return counters_; }

  private:
    AprilTagConfig config_;
    apriltag_family* family_ = nullptr;
    apriltag_detector* detector_ = nullptr;
    AprilTagCounters counters_;
};

}  // namespace kestrel::camera
