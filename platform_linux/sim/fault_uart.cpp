#include "platform_linux/sim/fault_uart.hpp"

namespace kestrel::sim {

std::size_t FaultyUart::apply(std::uint8_t* bytes, std::size_t n, std::uint64_t& corrupted,
                              std::uint64_t& lost) {
    std::size_t kept = 0;
    for (std::size_t i = 0; i < n; ++i) {
        // Two draws per byte whatever happens, so one rate does not reshuffle the other.
        const bool lose = rng_.uniform01() < loss_rate_;
        const bool flip = rng_.uniform01() < error_rate_;
        const auto bit = static_cast<std::uint8_t>(1u << rng_.below(8));
        if (lose) {
            ++lost;
            continue;
        }
        std::uint8_t b = bytes[i];
        if (flip) {
            b = static_cast<std::uint8_t>(b ^ bit);
            ++corrupted;
        }
        bytes[kept++] = b;
    }
    return kept;
}

hal::UartTransfer FaultyUart::read(std::uint8_t* buffer, std::size_t capacity) {
    while (true) {
        const hal::UartTransfer t = uart_.read(buffer, capacity);
        if (!enabled() || t.bytes == 0) return t;
        const std::size_t kept =
            apply(buffer, t.bytes, counters_.bytes_corrupted_rx, counters_.bytes_lost_rx);
        // All lost: read on, a caller stops at the first empty read.
        if (kept > 0) return {t.status, kept};
    }
}

hal::UartTransfer FaultyUart::write(const std::uint8_t* data, std::size_t length) {
    if (!enabled()) return uart_.write(data, length);
    scratch_.assign(data, data + length);
    const std::size_t kept =
        apply(scratch_.data(), length, counters_.bytes_corrupted_tx, counters_.bytes_lost_tx);
    std::size_t done = 0;
    while (done < kept) {
        const hal::UartTransfer t = uart_.write(scratch_.data() + done, kept - done);
        if (t.bytes == 0) break;
        done += t.bytes;
    }
    counters_.bytes_lost_tx += kept - done;
    return {hal::UartStatus::kOk, length};
}

}  // namespace kestrel::sim
