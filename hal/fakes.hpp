// Fakes of the hardware interfaces for tests and the simulator: scripted inputs, recorded
// outputs, all in fixed-capacity storage.
#pragma once

#include <cstddef>

#include "base/ring_buffer.hpp"
#include "base/static_vector.hpp"
#include "hal/autopilot_link.hpp"
#include "hal/depth_camera.hpp"
#include "hal/log.hpp"
#include "hal/target_cameras.hpp"
#include "hal/uart.hpp"

namespace kestrel::hal {

// Two byte queues: what the code under test writes, and what the test feeds it to read.
template <std::size_t Capacity>
class FakeUart final : public Uart {
  public:
    UartTransfer read(std::uint8_t* buffer, std::size_t capacity) override {
        if (closed_) return {UartStatus::kClosed, 0};
        std::size_t n = 0;
        while (n < capacity && !incoming_.empty()) {
            buffer[n++] = incoming_.front();
            incoming_.pop_front();
        }
        return {n == 0 ? UartStatus::kWouldBlock : UartStatus::kOk, n};
    }
    UartTransfer write(const std::uint8_t* data, std::size_t length) override {
        if (closed_) return {UartStatus::kClosed, 0};
        std::size_t n = 0;
        while (n < length && outgoing_.push(data[n])) ++n;
        return {n == 0 && length > 0 ? UartStatus::kWouldBlock : UartStatus::kOk, n};
    }
    std::size_t bytes_available() const override { return incoming_.size(); }

    // Test side.
    std::size_t feed(const std::uint8_t* data, std::size_t length) {
        std::size_t n = 0;
        while (n < length && incoming_.push(data[n])) ++n;
        return n;
    }
    std::size_t drain(std::uint8_t* out, std::size_t capacity) {
        std::size_t n = 0;
        while (n < capacity && !outgoing_.empty()) {
            out[n++] = outgoing_.front();
            outgoing_.pop_front();
        }
        return n;
    }
    void set_closed(bool closed) { closed_ = closed; }

  private:
    RingBuffer<std::uint8_t, Capacity> incoming_;
    RingBuffer<std::uint8_t, Capacity> outgoing_;
    bool closed_ = false;
};

template <std::size_t Capacity>
class FakeTargetCameras final : public TargetCameras {
  public:
    std::size_t poll(IVector<TargetDetection>& out) override {
        std::size_t n = 0;
        while (!pending_.empty() && out.push_back(pending_.front())) {
            pending_.pop_front();
            ++n;
        }
        return n;
    }
    Result<Eigen::Isometry3d> extrinsic(std::uint8_t camera_id) const override {
        if (camera_id >= kCameras) return Status::kNotFound;
        return extrinsics_[camera_id];
    }
    bool inject(const TargetDetection& d) { return pending_.push(d); }
    void set_extrinsic(std::uint8_t camera_id, const Eigen::Isometry3d& camera_to_body) {
        if (camera_id < kCameras) extrinsics_[camera_id] = camera_to_body;
    }

  private:
    static constexpr std::size_t kCameras = 4;
    RingBuffer<TargetDetection, Capacity> pending_;
    Eigen::Isometry3d extrinsics_[kCameras] = {
        Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity(),
        Eigen::Isometry3d::Identity()};
};

// Hands out frames the test set; the depth buffer stays the test's.
class FakeDepthCamera final : public DepthCamera {
  public:
    bool poll(map::DepthFrame& out) override {
        if (!has_frame_) return false;
        out = frame_;
        out.camera_to_body = extrinsic_;
        has_frame_ = false;
        return true;
    }
    Eigen::Isometry3d extrinsic() const override { return extrinsic_; }
    void inject(const map::DepthFrame& frame) {
        frame_ = frame;
        has_frame_ = true;
    }
    void set_extrinsic(const Eigen::Isometry3d& camera_to_body) { extrinsic_ = camera_to_body; }

  private:
    map::DepthFrame frame_;
    bool has_frame_ = false;
    Eigen::Isometry3d extrinsic_ = Eigen::Isometry3d::Identity();
};

// Records setpoints and commands; the test scripts the vehicle state and link health.
template <std::size_t Capacity>
class FakeAutopilotLink final : public AutopilotLink {
  public:
    bool poll_state(VehicleState& out) override {
        if (!has_new_state_) return false;
        out = state_;
        has_new_state_ = false;
        return true;
    }
    Status send_setpoint(const Setpoint& setpoint) override {
        setpoints_.push_overwrite(setpoint);
        ++setpoints_sent_;
        return health_.connected ? Status::kOk : Status::kNotReady;
    }
    Status command(AutopilotCommand command, double value) override {
        commands_.push_overwrite(Command{command, value});
        ++commands_sent_;
        return health_.connected ? Status::kOk : Status::kNotReady;
    }
    LinkHealth health() const override { return health_; }

    struct Command {
        AutopilotCommand command;
        double value;
    };
    void set_state(const VehicleState& state) {
        state_ = state;
        has_new_state_ = true;
    }
    void set_health(const LinkHealth& health) { health_ = health; }
    const RingBuffer<Setpoint, Capacity>& setpoints() const { return setpoints_; }
    const RingBuffer<Command, Capacity>& commands() const { return commands_; }
    std::uint64_t setpoints_sent() const { return setpoints_sent_; }
    std::uint64_t commands_sent() const { return commands_sent_; }

  private:
    VehicleState state_;
    bool has_new_state_ = false;
    LinkHealth health_{true, Timestamp(), Timestamp(), 0, 0};
    RingBuffer<Setpoint, Capacity> setpoints_;
    RingBuffer<Command, Capacity> commands_;
    std::uint64_t setpoints_sent_ = 0;
    std::uint64_t commands_sent_ = 0;
};

// Keeps the last messages in fixed-size slots.
template <std::size_t Lines, std::size_t Width = 96>
class FakeLog final : public Log {
  public:
    struct Line {
        LogLevel level;
        char text[Width];
    };
    void write(LogLevel level, const char* message) override {
        Line line{level, {}};
        std::size_t n = 0;
        while (n + 1 < Width && message[n] != '\0') {
            line.text[n] = message[n];
            ++n;
        }
        lines_.push_overwrite(line);
    }
    const RingBuffer<Line, Lines>& lines() const { return lines_; }

  private:
    RingBuffer<Line, Lines> lines_;
};

}  // namespace kestrel::hal
