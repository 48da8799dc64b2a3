// What the map integrates (depth images, point clouds) and what it reports per frame.
// Buffers belong to the caller and are read only during the integrate call.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>

#include "base/status.hpp"
#include "base/time.hpp"

namespace kestrel::map {

// Vehicle body pose in the world at a frame's timestamp (supplied by the caller).
struct BodyPose {
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
    Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
};

// Pinhole intrinsics of the optical frame: z forward, x right, y down.
struct PinholeIntrinsics {
    double fx = 0.0;
    double fy = 0.0;
    double cx = 0.0;
    double cy = 0.0;
};

// The tracked target, as predicted at the frame's timestamp: a vertical box of half width
// `radius` and height `height` centred on `center`. Readings on it are left out of integration
// (see target_mask.hpp) so the person followed never becomes a wall.
struct TargetMask {
    bool enabled = false;
    Eigen::Vector3d center = Eigen::Vector3d::Zero();
    double radius = 0.4;
    double height = 1.8;
};

struct DepthFrame {
    Timestamp stamp;
    int width = 0;
    int height = 0;
    const std::uint16_t* depth_mm = nullptr;  // row-major, `row_stride` elements per row
    int row_stride = 0;                       // 0 means `width`
    PinholeIntrinsics intrinsics;
    Eigen::Isometry3d camera_to_body = Eigen::Isometry3d::Identity();
    BodyPose body;
    TargetMask target;
};

struct PointCloudFrame {
    Timestamp stamp;
    const Eigen::Vector3d* points = nullptr;  // in the sensor frame
    std::size_t count = 0;
    Eigen::Isometry3d sensor_to_body = Eigen::Isometry3d::Identity();
    BodyPose body;
    TargetMask target;
};

enum class VoxelState : std::uint8_t { kUnknown, kFree, kOccupied, kOutside };
const char* to_string(VoxelState state);

// Why whole frames or single readings were not integrated (cumulative counters).
enum class MapReject : std::uint8_t {
    kFrameNotFinite,   // pose or extrinsic with NaN/Inf, or a degenerate quaternion
    kFrameOutOfOrder,  // timestamp not after the last integrated frame
    kFrameMalformed,   // null buffer, bad size or intrinsics
    kReadingInvalid,   // zero depth, NaN or Inf point
    kReadingTooNear,   // closer than min_range
    kReadingMasked,    // on the tracked target
    kRayOverBudget,    // merged ray dropped by the per-frame ray budget
    kCount
};
const char* to_string(MapReject reason);

struct IntegrationReport {
    Status status = Status::kOk;         // kBudgetExhausted: integrated up to the budget
    std::uint32_t readings = 0;          // pixels visited (after skip) or points given
    std::uint32_t readings_invalid = 0;  // zero, NaN, Inf
    std::uint32_t readings_too_near = 0;
    std::uint32_t readings_masked = 0;
    std::uint32_t readings_hit = 0;    // valid readings within range
    std::uint32_t readings_clear = 0;  // valid readings beyond max range (clear only)
    std::uint32_t rays_cast = 0;       // after merging readings that end in one voxel
    std::uint32_t rays_over_budget = 0;
    std::uint32_t voxels_hit = 0;     // voxels updated as hits (each at most once)
    std::uint32_t voxels_missed = 0;  // voxels updated as misses (each at most once)
    std::uint32_t ray_steps = 0;      // voxels traversed by all rays (work counter)
};

}  // namespace kestrel::map
