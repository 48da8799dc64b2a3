// hal::Uart over a Linux serial device: raw 8N1, no flow control, non-blocking, exclusive.
// Exclusive use is taken with flock(LOCK_EX | LOCK_NB) — TIOCEXCL does not stop root, and two
// processes writing MAVLink into one port corrupt each other's frames. Low latency
// (ASYNC_LOW_LATENCY, i.e. no FTDI-style 16 ms batching) is asked for and ignored if refused.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "hal/uart.hpp"

namespace kestrel::platform {

struct TermiosUartOptions {
    std::string device = "/dev/ttyUSB0";
    int baud = 921600;
    bool low_latency = true;
};

enum class UartOpenStatus : std::uint8_t {
    kOk,
    kBadDevice,         // missing, or not a terminal
    kBusy,              // another process holds the flock
    kPermissionDenied,  // open() refused (dialout group?)
    kUnsupportedBaud,
    kConfigFailed,  // tcgetattr / tcsetattr failed
};
const char* to_string(UartOpenStatus status);

class TermiosUart final : public hal::Uart {
  public:
    TermiosUart() = default;
    ~TermiosUart();
    TermiosUart(const TermiosUart&) = delete;
    TermiosUart& operator=(const TermiosUart&) = delete;

    // Closes any open device first. On failure error() says why, naming the device.
    UartOpenStatus open(const TermiosUartOptions& options);
    void close();
    bool is_open() const { return fd_ >= 0; }
    const std::string& error() const { return error_; }
    bool low_latency() const { return low_latency_; }
    int fd() const { return fd_; }

    hal::UartTransfer read(std::uint8_t* buffer, std::size_t capacity) override;
    hal::UartTransfer write(const std::uint8_t* data, std::size_t length) override;
    std::size_t bytes_available() const override;

  private:
    UartOpenStatus fail(UartOpenStatus status, const std::string& what, int error_number);

    int fd_ = -1;
    bool low_latency_ = false;
    std::string error_;
};

// The termios speed constant for a baud rate; false when Linux has none.
bool termios_speed(int baud, unsigned int& speed);

}  // namespace kestrel::platform
