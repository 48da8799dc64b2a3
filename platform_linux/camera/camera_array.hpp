// The target cameras on Linux: up to three cameras, each with its capture source, its own
// AprilTag detector and its own worker thread (capture and detection allocate, so they stay out
// of the core loop). A worker pushes hal::TargetDetection into its camera's fixed-size SPSC
// queue; poll(), called by the core loop, drains the queues without allocating or locking.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "base/spsc_queue.hpp"
#include "hal/target_cameras.hpp"
#include "map/map_frames.hpp"
#include "platform_linux/camera/apriltag_detector.hpp"
#include "platform_linux/camera/frame_source.hpp"

namespace kestrel::camera {

struct CameraSetup {
    std::uint8_t id = 0;                  // as reported in TargetDetection::camera_id
    map::PinholeIntrinsics intrinsics{};  // pixel centres at integer coordinates (OpenCV/ROS)
    Eigen::Isometry3d camera_to_body = Eigen::Isometry3d::Identity();  // optical -> body FLU
};

struct CameraArrayConfig {
    AprilTagConfig detector;
    int target_tag_id = -1;     // only this tag id is reported (-1 = every tag36h11 id)
    int grab_timeout_ms = 200;  // how long a worker waits for a frame before checking for stop
    int reopen_delay_ms = 500;  // after a device error, wait this long and open it again
};

// Cumulative, per camera; read while the workers run (each field is exact, the set is not a
// snapshot of one instant).
struct CameraCounters {
    std::uint64_t frames = 0;
    std::uint64_t detections = 0;     // pushed into the queue
    std::uint64_t other_tags = 0;     // detections of a tag id other than target_tag_id
    std::uint64_t queue_dropped = 0;  // queue full: the core loop did not poll in time
    std::uint64_t capture_errors = 0;
    std::uint64_t reopen_attempts = 0;
    bool ended = false;  // the source reported kEnd (replays)
};

class CameraArray final : public hal::TargetCameras {
  public:
    static constexpr std::size_t kMaxCameras = 3;
    static constexpr std::size_t kQueueCapacity = 64;  // per camera

    explicit CameraArray(const CameraArrayConfig& config);
    ~CameraArray();
    CameraArray(const CameraArray&) = delete;
    CameraArray& operator=(const CameraArray&) = delete;

    // Before start(): false with error() set on a duplicate id, a fourth camera, bad
    // intrinsics or a non-rigid extrinsic.
    bool add_camera(const CameraSetup& setup, std::unique_ptr<FrameSource> source);
    // Opens every source and starts the workers; false with error() naming the first camera
    // whose source could not be opened (nothing is started then).
    bool start();
    // Stops and joins the workers (called by the destructor).
    void stop();

    std::size_t poll(IVector<hal::TargetDetection>& out) override;
    Result<Eigen::Isometry3d> extrinsic(std::uint8_t camera_id) const override;

    std::size_t camera_count() const { return count_; }
    CameraCounters counters(std::uint8_t camera_id) const;
    // Whether every source has ended (replays) and every queue is drained.
    bool all_ended() const;
    std::string error() const;

  private:
    struct Camera;
    void run(Camera& camera);
    void set_error(const std::string& message);
    bool fail(const std::string& message);  // set_error, then false

    CameraArrayConfig config_;
    std::array<std::unique_ptr<Camera>, kMaxCameras> cameras_;
    std::size_t count_ = 0;
    std::size_t poll_start_ = 0;  // round-robin start, so no camera starves another
    std::atomic<bool> running_{false};
    mutable std::mutex error_mutex_;
    std::string error_;
};

}  // namespace kestrel::camera
