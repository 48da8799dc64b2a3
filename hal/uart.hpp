// Hardware abstraction: a serial port, non-blocking both ways.
#pragma once

#include <cstddef>
#include <cstdint>

namespace kestrel::hal {

enum class UartStatus : std::uint8_t { kOk, kWouldBlock, kClosed, kError };

struct UartTransfer {
    UartStatus status = UartStatus::kOk;
    std::size_t bytes = 0;  // moved by this call
};

class Uart {
  public:
    // Reads at most `capacity` bytes that are already there; never waits.
    virtual UartTransfer read(std::uint8_t* buffer, std::size_t capacity) = 0;
    // Queues at most `length` bytes; a partial write reports how many were taken.
    virtual UartTransfer write(const std::uint8_t* data, std::size_t length) = 0;
    virtual std::size_t bytes_available() const = 0;

  protected:
    ~Uart() = default;
};

}  // namespace kestrel::hal
