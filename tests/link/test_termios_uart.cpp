// The termios UART, the POSIX clock and the real-time set-up on a pty pair. A pty ignores the
// baud rate (and qemu-user silently drops speeds above 460800), so no read-back is asserted.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <termios.h>
#include <unistd.h>

#include <cstdlib>
#include <string>
#include <vector>

#include "platform_linux/link/posix_clock.hpp"
#include "platform_linux/link/realtime.hpp"
#include "platform_linux/link/termios_uart.hpp"

namespace kestrel::platform {
namespace {

// The master side for the test, and the slave held open (raw) so the pair stays up.
class PtyPair {
  public:
    PtyPair() {
        master_ = ::posix_openpt(O_RDWR | O_NOCTTY);
        if (master_ < 0 || ::grantpt(master_) != 0 || ::unlockpt(master_) != 0) return;
        const char* name = ::ptsname(master_);
        if (name == nullptr) return;
        slave_path_ = name;
        slave_ = ::open(name, O_RDWR | O_NOCTTY);
        if (slave_ < 0) return;
        termios tio{};
        ::tcgetattr(slave_, &tio);
        ::cfmakeraw(&tio);
        ::tcsetattr(slave_, TCSANOW, &tio);
        ::fcntl(master_, F_SETFL, ::fcntl(master_, F_GETFL) | O_NONBLOCK);
    }
    ~PtyPair() {
        if (slave_ >= 0) ::close(slave_);
        if (master_ >= 0) ::close(master_);
    }
    bool ok() const { return master_ >= 0 && slave_ >= 0; }
    const std::string& slave_path() const { return slave_path_; }
    int master() const { return master_; }

  private:
    int master_ = -1;
    int slave_ = -1;
    std::string slave_path_;
};

std::vector<std::uint8_t> pattern(std::size_t n) {
    std::vector<std::uint8_t> v(n);
    for (std::size_t i = 0; i < n; ++i) v[i] = static_cast<std::uint8_t>(i * 7 + 3);
    return v;
}

// Reads until `want` bytes arrived or about a second passed.
template <typename ReadOnce>
std::vector<std::uint8_t> read_all(std::size_t want, ReadOnce read_once) {
    std::vector<std::uint8_t> got;
    PosixClock clock;
    const Timestamp end = clock.now() + Duration::from_ms(1000);
    std::uint8_t buffer[512];
    while (got.size() < want && clock.now() < end) {
        const std::size_t n = read_once(buffer, sizeof buffer);
        if (n == 0) clock.sleep_until(clock.now() + Duration::from_ms(1));
        got.insert(got.end(), buffer, buffer + n);
    }
    return got;
}

TEST(TermiosUart, MovesBytesBothWaysOverAPty) {
    PtyPair pty;
    ASSERT_TRUE(pty.ok());
    TermiosUart uart;
    ASSERT_EQ(uart.open({pty.slave_path(), 921600, true}), UartOpenStatus::kOk) << uart.error();
    ASSERT_TRUE(uart.is_open());
    std::uint8_t buffer[64];
    EXPECT_EQ(uart.read(buffer, sizeof buffer).status, hal::UartStatus::kWouldBlock);

    // Every byte value, including the ones a cooked terminal would eat (XON/XOFF, CR, ^C).
    const std::vector<std::uint8_t> in = pattern(1000);
    ASSERT_EQ(::write(pty.master(), in.data(), in.size()), static_cast<ssize_t>(in.size()));
    const std::vector<std::uint8_t> got = read_all(in.size(), [&](std::uint8_t* b, std::size_t c) {
        const hal::UartTransfer t = uart.read(b, c);
        EXPECT_NE(t.status, hal::UartStatus::kError);
        return t.bytes;
    });
    EXPECT_EQ(got, in);

    const std::vector<std::uint8_t> out = pattern(700);
    std::size_t written = 0;
    while (written < out.size()) {
        const hal::UartTransfer t = uart.write(out.data() + written, out.size() - written);
        ASSERT_NE(t.status, hal::UartStatus::kError);
        written += t.bytes;
    }
    const std::vector<std::uint8_t> back =
        read_all(out.size(), [&](std::uint8_t* b, std::size_t c) {
            const ssize_t n = ::read(pty.master(), b, c);
            return n > 0 ? static_cast<std::size_t>(n) : std::size_t{0};
        });
    EXPECT_EQ(back, out);
}

TEST(TermiosUart, ASecondOpenOfTheSameDeviceIsRefused) {
    PtyPair pty;
    ASSERT_TRUE(pty.ok());
    TermiosUart first;
    ASSERT_EQ(first.open({pty.slave_path(), 115200, false}), UartOpenStatus::kOk);
    TermiosUart second;
    EXPECT_EQ(second.open({pty.slave_path(), 115200, false}), UartOpenStatus::kBusy);
    EXPECT_FALSE(second.is_open());
    EXPECT_NE(second.error().find("in use"), std::string::npos) << second.error();
    EXPECT_NE(second.error().find(pty.slave_path()), std::string::npos);
    first.close();
    EXPECT_EQ(second.open({pty.slave_path(), 115200, false}), UartOpenStatus::kOk);
}

TEST(TermiosUart, BadDevicesAndBaudRatesAreReported) {
    TermiosUart uart;
    EXPECT_EQ(uart.open({"/dev/kestrel_no_such_port", 921600, true}), UartOpenStatus::kBadDevice);
    EXPECT_NE(uart.error().find("/dev/kestrel_no_such_port"), std::string::npos);
    EXPECT_EQ(uart.open({"/dev/null", 921600, true}), UartOpenStatus::kBadDevice);
    EXPECT_NE(uart.error().find("not a terminal"), std::string::npos);
    EXPECT_EQ(uart.open({"/dev/null", 12345, true}), UartOpenStatus::kUnsupportedBaud);
    std::uint8_t b[4];
    EXPECT_EQ(uart.read(b, 4).status, hal::UartStatus::kClosed);
    EXPECT_EQ(uart.write(b, 4).status, hal::UartStatus::kClosed);
    EXPECT_EQ(uart.bytes_available(), 0U);
}

TEST(PosixClock, IsMonotonicAndSleepsToAnAbsoluteDeadline) {
    PosixClock clock;
    const Timestamp start = clock.now();
    const Timestamp deadline = start + Duration::from_ms(20);
    clock.sleep_until(deadline);
    const Timestamp woke = clock.now();
    EXPECT_GE(woke, deadline);
    clock.sleep_until(start);  // in the past: returns at once
    EXPECT_GE(clock.now(), woke);
}

TEST(Realtime, NoRtSkipsEverythingAndFallbacksAreExplained) {
    RealtimeOptions no_rt;
    no_rt.no_rt = true;
    const RealtimeReport skipped = setup_realtime(no_rt);
    EXPECT_TRUE(skipped.skipped);
    EXPECT_FALSE(skipped.fifo);
    EXPECT_NE(skipped.summary().find("--no-rt"), std::string::npos);
    // Without the real-time steps, only an impossible CPU: a warning, never a failure.
    RealtimeOptions pin;
    pin.lock_memory = false;
    pin.fifo_priority = 0;
    pin.cpu = 100000;
    const RealtimeReport r = setup_realtime(pin);
    EXPECT_FALSE(r.pinned);
    ASSERT_EQ(r.warnings.size(), 1U);
    EXPECT_NE(r.summary().find("not pinned"), std::string::npos);
}

}  // namespace
}  // namespace kestrel::platform
