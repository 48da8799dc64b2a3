#include "platform_linux/camera/apriltag_detector.hpp"

#include <apriltag/apriltag.h>
#include <apriltag/apriltag_pose.h>
#include <apriltag/tag36h11.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

namespace kestrel::camera {
namespace {

// libapriltag does not export matd_destroy; upstream its body is free(), which is what the pose
// matrices (allocated with calloc) need.
void free_pose(apriltag_pose_t& pose) {
    std::free(pose.R);
    std::free(pose.t);
    pose.R = nullptr;
    pose.t = nullptr;
}

bool intrinsics_valid(const map::PinholeIntrinsics& k) {
    return std::isfinite(k.fx) && std::isfinite(k.fy) && std::isfinite(k.cx) &&
           std::isfinite(k.cy) && k.fx > 0.0 && k.fy > 0.0;
}

}  // namespace

std::string AprilTagConfig::validate() const {
    if (!(tag_size_m > 0.0) || !std::isfinite(tag_size_m)) return "tag size must be > 0 m";
    if (!(decimation >= 1.0) || decimation > 8.0) return "decimation must be in [1, 8]";
    if (threads < 1 || threads > 16) return "threads must be in [1, 16]";
    if (!(blur_sigma >= 0.0) || blur_sigma > 5.0) return "blur sigma must be in [0, 5]";
    if (max_hamming < 0 || max_hamming > 2) return "max hamming must be in [0, 2]";
    if (!(min_decision_margin >= 0.0)) return "min decision margin must be >= 0";
    if (!(max_pose_error > 0.0)) return "max pose error must be > 0";
    return {};
}

AprilTagDetector::AprilTagDetector(const AprilTagConfig& config) : config_(config) {
    family_ = tag36h11_create();
    detector_ = apriltag_detector_create();
    apriltag_detector_add_family_bits(detector_, family_, std::clamp(config_.max_hamming, 0, 2));
    detector_->quad_decimate = static_cast<float>(std::clamp(config_.decimation, 1.0, 8.0));
    detector_->quad_sigma = static_cast<float>(std::clamp(config_.blur_sigma, 0.0, 5.0));
    detector_->nthreads = std::clamp(config_.threads, 1, 16);
    detector_->refine_edges = config_.refine_edges;
    detector_->debug = false;
}

AprilTagDetector::~AprilTagDetector() {
    apriltag_detector_destroy(detector_);
    tag36h11_destroy(family_);
}

std::size_t AprilTagDetector::detect(const GreyImage& image,
                                     const map::PinholeIntrinsics& intrinsics,
                                     std::vector<TagDetection>& out) {
    out.clear();
    ++counters_.frames;
    if (!image.valid() || !intrinsics_valid(intrinsics)) {
        ++counters_.bad_frames;
        return 0;
    }
    // The detector reads the image only (it decimates / blurs into its own copies).
    image_u8_t view{image.width, image.height, image.stride,
                    const_cast<std::uint8_t*>(image.pixels)};
    zarray_t* found = apriltag_detector_detect(detector_, &view);
    for (int i = 0; i < zarray_size(found); ++i) {
        apriltag_detection_t* det = nullptr;
        zarray_get(found, i, &det);
        if (det->decision_margin < config_.min_decision_margin) {
            ++counters_.weak_dropped;
            continue;
        }
        // libapriltag's corners put pixel centres at i + 0.5; PinholeIntrinsics (as OpenCV and
        // ROS calibrations) put them at i, so the principal point moves by half a pixel.
        apriltag_detection_info_t info{det,           config_.tag_size_m,  intrinsics.fx,
                                       intrinsics.fy, intrinsics.cx + 0.5, intrinsics.cy + 0.5};
        apriltag_pose_t pose{nullptr, nullptr};
        const double error = estimate_tag_pose(&info, &pose);
        TagDetection tag;
        bool finite = pose.R != nullptr && pose.t != nullptr && std::isfinite(error);
        if (finite) {
            Eigen::Matrix3d rotation;
            for (int r = 0; r < 3; ++r) {
                for (int c = 0; c < 3; ++c) rotation(r, c) = pose.R->data[r * 3 + c];
                tag.position[r] = pose.t->data[r];
            }
            finite = rotation.allFinite() && tag.position.allFinite();
            if (finite) tag.orientation = Eigen::Quaterniond(rotation).normalized();
        }
        free_pose(pose);
        if (!finite || error > config_.max_pose_error || tag.position.z() <= 0.0) {
            ++counters_.pose_dropped;
            continue;
        }
        tag.tag_id = static_cast<std::uint16_t>(det->id);
        tag.decision_margin = det->decision_margin;
        tag.pose_error = error;
        tag.hamming = det->hamming;
        out.push_back(tag);
    }
    apriltag_detections_destroy(found);
    counters_.detections += out.size();
    return out.size();
}

}  // namespace kestrel::camera
