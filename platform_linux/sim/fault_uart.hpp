// uart_corruption (HIL): a hal::Uart decorator for the HIL host's pty that, while enabled,
// flips one random bit of a byte with `byte_error_rate` and loses a byte with
// `byte_loss_rate`, in both directions (host -> flight on write, flight -> host on read).
// Seeded: the same scenario corrupts the same bytes. Lost bytes never reach the other side
// (the lockstep byte counts are those the pty really carried).
#pragma once

#include <cstdint>
#include <vector>

#include "base/rng.hpp"
#include "hal/uart.hpp"

namespace kestrel::sim {

struct UartFaultCounters {
    std::uint64_t bytes_corrupted_tx = 0;  // host -> flight
    std::uint64_t bytes_lost_tx = 0;
    std::uint64_t bytes_corrupted_rx = 0;  // flight -> host
    std::uint64_t bytes_lost_rx = 0;
    std::uint64_t acted() const {
        return bytes_corrupted_tx + bytes_lost_tx + bytes_corrupted_rx + bytes_lost_rx;
    }
};

class FaultyUart final : public hal::Uart {
  public:
    // `uart` must outlive this object.
    FaultyUart(hal::Uart& uart, std::uint64_t seed) : uart_(uart), rng_(seed) {}

    // Rates for the current step; both 0 passes every byte through untouched (no draws).
    void set_rates(double byte_error_rate, double byte_loss_rate) {
        error_rate_ = byte_error_rate;
        loss_rate_ = byte_loss_rate;
    }

    hal::UartTransfer read(std::uint8_t* buffer, std::size_t capacity) override;
    // Takes all `length` bytes (the ones the pty does not accept are counted as lost).
    hal::UartTransfer write(const std::uint8_t* data, std::size_t length) override;
    std::size_t bytes_available() const override { return uart_.bytes_available(); }

    const UartFaultCounters& counters() const { return counters_; }

  private:
    bool enabled() const { return error_rate_ > 0.0 || loss_rate_ > 0.0; }
    // Applies the faults in place; returns the bytes kept (compacted to the front).
    std::size_t apply(std::uint8_t* bytes, std::size_t n, std::uint64_t& corrupted,
                      std::uint64_t& lost);

    hal::Uart& uart_;
    Rng rng_;
    double error_rate_ = 0.0;
    double loss_rate_ = 0.0;
    std::vector<std::uint8_t> scratch_;
    UartFaultCounters counters_;
};

}  // namespace kestrel::sim
