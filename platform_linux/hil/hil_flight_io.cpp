#include "platform_linux/hil/hil_flight_io.hpp"

#include <poll.h>

#include <algorithm>
#include <chrono>

namespace kestrel::hil {

void SocketTargetCameras::set_extrinsics(const std::vector<Eigen::Isometry3d>& camera_to_body) {
    count_ = std::min(camera_to_body.size(), kMaxCameras);
    for (std::size_t i = 0; i < count_; ++i) extrinsics_[i] = camera_to_body[i];
}

bool SocketTargetCameras::push(const hal::TargetDetection& d) {
    ++received_;
    if (!queue_.push(d)) {
        ++overflows_;
        return false;
    }
    return true;
}

std::size_t SocketTargetCameras::poll(IVector<hal::TargetDetection>& out) {
    std::size_t n = 0;
    while (!queue_.empty() && out.push_back(queue_.front())) {
        queue_.pop_front();
        ++n;
    }
    return n;
}

Result<Eigen::Isometry3d> SocketTargetCameras::extrinsic(std::uint8_t camera_id) const {
    if (camera_id >= count_) return Status::kNotFound;
    return extrinsics_[camera_id];
}

void SocketDepthCamera::configure(int width, int height) {
    width_ = width;
    height_ = height;
    const auto size = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
    for (auto& image : images_) image.assign(size, 0);
}

bool SocketDepthCamera::store(const DepthFrameMessage& m) {
    if (!configured() || m.width != width_ || m.height != height_) {
        ++rejected_;
        return false;
    }
    const int receiving = 1 - delivered_;
    expand_depth(m, images_[static_cast<std::size_t>(receiving)].data());
    frame_ = map::DepthFrame{};
    frame_.stamp = m.stamp;
    frame_.width = m.width;
    frame_.height = m.height;
    frame_.intrinsics = m.intrinsics;
    extrinsic_ = m.camera_to_body;
    has_new_ = true;
    ++received_;
    return true;
}

bool SocketDepthCamera::poll(map::DepthFrame& out) {
    if (!has_new_) return false;
    delivered_ = 1 - delivered_;  // the image just received is handed out
    out = frame_;
    out.depth_mm = images_[static_cast<std::size_t>(delivered_)].data();
    out.camera_to_body = extrinsic_;
    has_new_ = false;
    return true;
}

hal::UartTransfer CountingUart::read(std::uint8_t* buffer, std::size_t capacity) {
    const hal::UartTransfer t = inner_.read(buffer, capacity);
    read_ += t.bytes;
    return t;
}

hal::UartTransfer CountingUart::write(const std::uint8_t* data, std::size_t length) {
    const hal::UartTransfer t = inner_.write(data, length);
    written_ += t.bytes;
    return t;
}

bool CountingUart::wait_received(std::uint64_t total, double timeout_s) const {
    const auto start = std::chrono::steady_clock::now();
    while (read_ + inner_.bytes_available() < total) {
        const double left =
            timeout_s -
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (left <= 0 || fd_ < 0) return false;
        // POLLIN stays set while any byte waits, so poll briefly rather than on readiness.
        pollfd p{fd_, POLLIN, 0};
        (void)::poll(&p, 1, 1);
    }
    return true;
}

bool FlightEndpoint::connect(const std::string& path, double timeout_s, std::string& error) {
    const int fd = connect_within(path, timeout_s, error);
    if (fd < 0) return false;
    channel_.reset(fd);
    const Receive r = channel_.receive(raw_, timeout_s);
    if (r != Receive::kMessage || !decode(raw_, hello_)) {
        error = std::string("no valid HELLO from the HIL host (") +
                (r == Receive::kMessage ? "malformed" : to_string(r)) + ")";
        return false;
    }
    if (hello_.version != kVersion) {
        error = "HIL protocol version " + std::to_string(hello_.version) + ", expected " +
                std::to_string(kVersion);
        return false;
    }
    cameras_.set_extrinsics(hello_.camera_to_body);
    if (hello_.depth_width > 0 && hello_.depth_height > 0)
        depth_.configure(hello_.depth_width, hello_.depth_height);
    return true;
}

StepEvent FlightEndpoint::wait_step(TimeStep& step, double timeout_s) {
    while (true) {
        const Receive r = channel_.receive(raw_, timeout_s);
        if (r == Receive::kInterrupted) return StepEvent::kInterrupted;
        if (r != Receive::kMessage) {
            error_ = std::string("HIL socket: ") + to_string(r);
            return StepEvent::kFailed;
        }
        bool ok = true;
        switch (raw_.type) {
            case MessageType::kTimeStep:
                if (decode(raw_, step)) return StepEvent::kStep;
                ok = false;
                break;
            case MessageType::kEnd:
                return StepEvent::kEnd;
            case MessageType::kDetection: {
                hal::TargetDetection d;
                ok = decode(raw_, d);
                if (ok) cameras_.push(d);
                break;
            }
            case MessageType::kDepthFrame:
                ok = decode(raw_, depth_message_);
                if (ok) depth_.store(depth_message_);
                break;
            default:
                ok = false;
                break;
        }
        if (!ok) ++malformed_;
    }
}

bool FlightEndpoint::send_ack(const Ack& ack) {
    out_.clear();
    append_ack(ack, out_);
    return channel_.send(out_);
}

bool FlightEndpoint::send_stats(const Stats& stats) {
    out_.clear();
    append_stats(stats, out_);
    return channel_.send(out_);
}

}  // namespace kestrel::hil
