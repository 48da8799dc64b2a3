#include "platform_linux/camera/camera_array.hpp"

#include <chrono>
#include <cmath>
#include <vector>

namespace kestrel::camera {

struct CameraArray::Camera {
    CameraSetup setup;
    std::unique_ptr<FrameSource> source;
    SpscQueue<hal::TargetDetection, kQueueCapacity> queue;
    std::thread worker;
    std::atomic<std::uint64_t> frames{0};
    std::atomic<std::uint64_t> detections{0};
    std::atomic<std::uint64_t> other_tags{0};
    std::atomic<std::uint64_t> capture_errors{0};
    std::atomic<std::uint64_t> reopen_attempts{0};
    std::atomic<bool> ended{false};
};

CameraArray::CameraArray(const CameraArrayConfig& config) : config_(config) {}

CameraArray::~CameraArray() { stop(); }

void CameraArray::set_error(const std::string& message) {
    std::lock_guard<std::mutex> lock(error_mutex_);
    error_ = message;
}

bool CameraArray::fail(const std::string& message) {
    set_error(message);
    return false;
}

std::string CameraArray::error() const {
    std::lock_guard<std::mutex> lock(error_mutex_);
    return error_;
}

bool CameraArray::add_camera(const CameraSetup& setup, std::unique_ptr<FrameSource> source) {
    const std::string name = "camera " + std::to_string(setup.id);
    if (running_) return fail(name + ": cameras are added before start()");
    if (count_ >= kMaxCameras) return fail(name + ": at most 3 cameras");
    if (source == nullptr) return fail(name + ": no frame source");
    for (std::size_t i = 0; i < count_; ++i) {
        if (cameras_[i]->setup.id == setup.id) return fail(name + ": duplicate id");
    }
    const map::PinholeIntrinsics& k = setup.intrinsics;
    if (!(k.fx > 0.0 && k.fy > 0.0 && std::isfinite(k.fx) && std::isfinite(k.fy) &&
          std::isfinite(k.cx) && std::isfinite(k.cy))) {
        return fail(name + ": intrinsics need fx, fy > 0 and finite cx, cy");
    }
    const Eigen::Matrix3d r = setup.camera_to_body.linear();
    if (!setup.camera_to_body.matrix().allFinite() || !(r.transpose() * r).isIdentity(1e-6) ||
        r.determinant() < 0.0) {
        return fail(name + ": extrinsic is not a rigid transform");
    }
    auto camera = std::make_unique<Camera>();
    camera->setup = setup;
    camera->source = std::move(source);
    cameras_[count_++] = std::move(camera);
    return true;
}

bool CameraArray::start() {
    if (running_) return true;
    const std::string bad = config_.detector.validate();
    if (!bad.empty()) return fail("AprilTag detector: " + bad);
    for (std::size_t i = 0; i < count_; ++i) {
        Camera& camera = *cameras_[i];
        if (!camera.source->open()) {
            set_error("camera " + std::to_string(camera.setup.id) + ": " + camera.source->error());
            for (std::size_t j = 0; j < i; ++j) cameras_[j]->source->close();
            return false;
        }
    }
    running_ = true;
    for (std::size_t i = 0; i < count_; ++i) {
        Camera& camera = *cameras_[i];
        camera.worker = std::thread([this, &camera] { run(camera); });
    }
    return true;
}

void CameraArray::stop() {
    running_ = false;
    for (std::size_t i = 0; i < count_; ++i) {
        Camera& camera = *cameras_[i];
        if (camera.worker.joinable()) {
            camera.worker.join();
            camera.source->close();
        }
    }
}

void CameraArray::run(Camera& camera) {
    AprilTagDetector detector(config_.detector);  // one per thread: libapriltag is not shared
    std::vector<TagDetection> tags;
    Frame frame;
    while (running_) {
        const CaptureStatus status = camera.source->grab(frame, config_.grab_timeout_ms);
        if (status == CaptureStatus::kTimeout) continue;
        if (status == CaptureStatus::kEnd) {
            camera.ended = true;
            return;
        }
        if (status == CaptureStatus::kError) {
            ++camera.capture_errors;
            set_error("camera " + std::to_string(camera.setup.id) + ": " + camera.source->error());
            camera.source->close();
            std::this_thread::sleep_for(std::chrono::milliseconds(config_.reopen_delay_ms));
            ++camera.reopen_attempts;
            (void)camera.source->open();
            continue;
        }
        ++camera.frames;
        detector.detect(frame.image, camera.setup.intrinsics, tags);
        for (const TagDetection& tag : tags) {
            if (config_.target_tag_id >= 0 && tag.tag_id != config_.target_tag_id) {
                ++camera.other_tags;
                continue;
            }
            hal::TargetDetection detection;
            detection.camera_id = camera.setup.id;
            detection.stamp = frame.stamp;
            detection.tag_id = tag.tag_id;
            detection.position = tag.position;
            detection.orientation = tag.orientation;
            if (camera.queue.push(detection)) ++camera.detections;
        }
    }
}

std::size_t CameraArray::poll(IVector<hal::TargetDetection>& out) {
    std::size_t appended = 0;
    if (count_ == 0) return 0;
    hal::TargetDetection detection;
    for (std::size_t k = 0; k < count_ && !out.full(); ++k) {
        Camera& camera = *cameras_[(poll_start_ + k) % count_];
        while (!out.full() && camera.queue.pop(detection)) {
            (void)out.push_back(detection);
            ++appended;
        }
    }
    poll_start_ = (poll_start_ + 1) % count_;
    return appended;
}

Result<Eigen::Isometry3d> CameraArray::extrinsic(std::uint8_t camera_id) const {
    for (std::size_t i = 0; i < count_; ++i) {
        if (cameras_[i]->setup.id == camera_id) return cameras_[i]->setup.camera_to_body;
    }
    return Status::kNotFound;
}

CameraCounters CameraArray::counters(std::uint8_t camera_id) const {
    CameraCounters c;
    for (std::size_t i = 0; i < count_; ++i) {
        const Camera& camera = *cameras_[i];
        if (camera.setup.id != camera_id) continue;
        c.frames = camera.frames;
        c.detections = camera.detections;
        c.other_tags = camera.other_tags;
        c.queue_dropped = camera.queue.dropped();
        c.capture_errors = camera.capture_errors;
        c.reopen_attempts = camera.reopen_attempts;
        c.ended = camera.ended;
    }
    return c;
}

bool CameraArray::all_ended() const {
    for (std::size_t i = 0; i < count_; ++i) {
        if (!cameras_[i]->ended || cameras_[i]->queue.size() != 0) return false;
    }
    return true;
}

}  // namespace kestrel::camera
