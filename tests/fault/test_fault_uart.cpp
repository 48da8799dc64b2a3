// uart_corruption's pty decorator: bytes flipped and lost at the given rates in both
// directions, seeded, pass-through when the rates are 0.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "platform_linux/sim/fault_uart.hpp"

namespace kestrel::sim {
namespace {

// A loopback UART: what is written can be read back.
class LoopbackUart final : public hal::Uart {
  public:
    hal::UartTransfer read(std::uint8_t* buffer, std::size_t capacity) override {
        const std::size_t n = std::min(capacity, bytes_.size() - read_);
        if (n == 0) return {hal::UartStatus::kWouldBlock, 0};
        std::memcpy(buffer, bytes_.data() + read_, n);
        read_ += n;
        return {hal::UartStatus::kOk, n};
    }
    hal::UartTransfer write(const std::uint8_t* data, std::size_t length) override {
        bytes_.insert(bytes_.end(), data, data + length);
        return {hal::UartStatus::kOk, length};
    }
    std::size_t bytes_available() const override { return bytes_.size() - read_; }
    std::vector<std::uint8_t> bytes_;
    std::size_t read_ = 0;
};

std::vector<std::uint8_t> pattern(std::size_t n) {
    std::vector<std::uint8_t> v(n);
    for (std::size_t i = 0; i < n; ++i) v[i] = static_cast<std::uint8_t>(i * 7 + 3);
    return v;
}

TEST(FaultUart, ZeroRatesPassEverythingThrough) {
    LoopbackUart inner;
    FaultyUart uart(inner, 1);
    const std::vector<std::uint8_t> data = pattern(1000);
    EXPECT_EQ(uart.write(data.data(), data.size()).bytes, data.size());
    std::vector<std::uint8_t> back(2000);
    EXPECT_EQ(uart.read(back.data(), back.size()).bytes, data.size());
    back.resize(data.size());
    EXPECT_EQ(back, data);
    EXPECT_EQ(uart.counters().acted(), 0u);
}

TEST(FaultUart, WritesAreCorruptedAndLostAtTheRates) {
    LoopbackUart inner;
    FaultyUart uart(inner, 7);
    uart.set_rates(0.01, 0.02);
    const std::vector<std::uint8_t> data = pattern(100000);
    // The whole chunk is taken; lost bytes never reach the pty.
    EXPECT_EQ(uart.write(data.data(), data.size()).bytes, data.size());
    const UartFaultCounters& c = uart.counters();
    EXPECT_NEAR(static_cast<double>(c.bytes_lost_tx), 2000.0, 200.0);
    EXPECT_NEAR(static_cast<double>(c.bytes_corrupted_tx), 1000.0, 150.0);
    EXPECT_EQ(inner.bytes_.size(), data.size() - c.bytes_lost_tx);
    EXPECT_EQ(c.bytes_corrupted_rx + c.bytes_lost_rx, 0u);
}

TEST(FaultUart, ReadsAreCorruptedAndLostAndSeeded) {
    const std::vector<std::uint8_t> data = pattern(50000);
    std::vector<std::uint8_t> got[2];
    for (auto& out : got) {
        LoopbackUart inner;
        inner.write(data.data(), data.size());
        FaultyUart uart(inner, 11);
        uart.set_rates(0.05, 0.05);
        std::uint8_t chunk[512];
        while (true) {
            const hal::UartTransfer t = uart.read(chunk, sizeof chunk);
            if (t.bytes == 0) break;
            out.insert(out.end(), chunk, chunk + t.bytes);
        }
        EXPECT_EQ(out.size(), data.size() - uart.counters().bytes_lost_rx);
        EXPECT_GT(uart.counters().bytes_corrupted_rx, 2000u);
        EXPECT_EQ(uart.counters().bytes_corrupted_tx, 0u);
    }
    EXPECT_EQ(got[0], got[1]);  // the same seed corrupts the same bytes
}

TEST(FaultUart, AFlippedByteDiffersInOneBit) {
    LoopbackUart inner;
    FaultyUart uart(inner, 5);
    uart.set_rates(0.1, 0.0);
    const std::vector<std::uint8_t> data = pattern(10000);
    uart.write(data.data(), data.size());
    ASSERT_EQ(inner.bytes_.size(), data.size());
    std::size_t differing = 0;
    for (std::size_t i = 0; i < data.size(); ++i) {
        const unsigned diff = static_cast<unsigned>(inner.bytes_[i] ^ data[i]);
        if (diff == 0) continue;
        ++differing;
        EXPECT_EQ(diff & (diff - 1), 0u) << i;
    }
    EXPECT_EQ(differing, uart.counters().bytes_corrupted_tx);
}

TEST(FaultUart, EverythingLostReadsAsEmpty) {
    LoopbackUart inner;
    const std::vector<std::uint8_t> data = pattern(3000);
    inner.write(data.data(), data.size());
    FaultyUart uart(inner, 2);
    uart.set_rates(0.0, 1.0);
    std::uint8_t chunk[256];
    EXPECT_EQ(uart.read(chunk, sizeof chunk).bytes, 0u);
    EXPECT_EQ(uart.counters().bytes_lost_rx, data.size());
}

}  // namespace
}  // namespace kestrel::sim
