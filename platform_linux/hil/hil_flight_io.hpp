// The flight side of the HIL: a hal::Clock that follows the host's lockstep time, target cameras
// and a depth camera fed from the HIL socket, a byte-counting UART wrapper for exact lockstep
// over the pty, and the endpoint that reads the socket and dispatches what arrives.
//
// Storage is sized at start-up (the depth image from HELLO); the per-step path does not allocate
// except inside the socket decoder, which is platform code outside the core's loop contract.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "base/ring_buffer.hpp"
#include "hal/clock.hpp"
#include "hal/depth_camera.hpp"
#include "hal/target_cameras.hpp"
#include "hal/uart.hpp"
#include "platform_linux/hil/hil_socket.hpp"

namespace kestrel::hil {

// Time is the host's: set by each TIME_STEP, never read from the OS.
class SocketClock final : public hal::Clock {
  public:
    Timestamp now() const override { return now_; }
    void set(Timestamp t) { now_ = t; }

  private:
    Timestamp now_;
};

class SocketTargetCameras final : public hal::TargetCameras {
  public:
    static constexpr std::size_t kQueue = 64;
    static constexpr std::size_t kMaxCameras = 8;

    void set_extrinsics(const std::vector<Eigen::Isometry3d>& camera_to_body);
    // False (and counted) when the queue is full.
    bool push(const hal::TargetDetection& d);

    std::size_t poll(IVector<hal::TargetDetection>& out) override;
    Result<Eigen::Isometry3d> extrinsic(std::uint8_t camera_id) const override;

    std::size_t cameras() const { return count_; }
    std::uint64_t received() const { return received_; }
    std::uint64_t overflows() const { return overflows_; }

  private:
    RingBuffer<hal::TargetDetection, kQueue> queue_;
    std::array<Eigen::Isometry3d, kMaxCameras> extrinsics_{};
    std::size_t count_ = 0;
    std::uint64_t received_ = 0;
    std::uint64_t overflows_ = 0;
};

class SocketDepthCamera final : public hal::DepthCamera {
  public:
    // Sizes both image buffers once.
    void configure(int width, int height);
    // False (counted) for a frame of another size than configured.
    bool store(const DepthFrameMessage& m);

    bool poll(map::DepthFrame& out) override;
    Eigen::Isometry3d extrinsic() const override { return extrinsic_; }

    bool configured() const { return width_ > 0; }
    std::uint64_t received() const { return received_; }
    std::uint64_t rejected() const { return rejected_; }

  private:
    int width_ = 0;
    int height_ = 0;
    std::array<std::vector<std::uint16_t>, 2> images_;
    int delivered_ = 0;  // the image poll() handed out; the other one receives
    bool has_new_ = false;
    map::DepthFrame frame_;
    Eigen::Isometry3d extrinsic_ = Eigen::Isometry3d::Identity();
    std::uint64_t received_ = 0;
    std::uint64_t rejected_ = 0;
};

// Counts the bytes through a UART so the lockstep can wait for exactly the bytes the host has
// written before a step (`fd` is polled for them; -1: no waiting, e.g. a fake UART).
class CountingUart final : public hal::Uart {
  public:
    CountingUart(hal::Uart& inner, int fd) : inner_(inner), fd_(fd) {}
    hal::UartTransfer read(std::uint8_t* buffer, std::size_t capacity) override;
    hal::UartTransfer write(const std::uint8_t* data, std::size_t length) override;
    std::size_t bytes_available() const override { return inner_.bytes_available(); }

    // Waits until `total` bytes have been read or are waiting; false after `timeout_s`.
    bool wait_received(std::uint64_t total, double timeout_s) const;
    std::uint64_t bytes_read() const { return read_; }
    std::uint64_t bytes_written() const { return written_; }

  private:
    hal::Uart& inner_;
    int fd_;
    std::uint64_t read_ = 0;
    std::uint64_t written_ = 0;
};

// What the flight side's step loop gets from the socket.
enum class StepEvent : std::uint8_t { kStep, kEnd, kInterrupted, kFailed };

class FlightEndpoint {
  public:
    FlightEndpoint(SocketTargetCameras& cameras, SocketDepthCamera& depth)
        : cameras_(cameras), depth_(depth) {}

    // Connects and waits for HELLO (which configures the cameras); false with `error`.
    bool connect(const std::string& path, double timeout_s, std::string& error);
    const Hello& hello() const { return hello_; }

    // Dispatches detections and depth frames until the next TIME_STEP (kStep, in `step`) or
    // END (kEnd); kFailed with error() on a timeout, a closed socket or a malformed message.
    StepEvent wait_step(TimeStep& step, double timeout_s);
    bool send_ack(const Ack& ack);
    bool send_stats(const Stats& stats);
    const std::string& error() const { return error_; }
    const Channel& channel() const { return channel_; }
    std::uint64_t malformed() const { return malformed_; }

  private:
    SocketTargetCameras& cameras_;
    SocketDepthCamera& depth_;
    Channel channel_;
    Hello hello_;
    RawMessage raw_;
    DepthFrameMessage depth_message_;
    std::vector<std::uint8_t> out_;
    std::string error_;
    std::uint64_t malformed_ = 0;
};

}  // namespace kestrel::hil
