#include "platform_linux/link/termios_uart.hpp"

#include <fcntl.h>
#include <linux/serial.h>
#include <sys/file.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace kestrel::platform {

const char* to_string(UartOpenStatus status) {
    switch (status) {
        case UartOpenStatus::kOk:
            return "ok";
        case UartOpenStatus::kBadDevice:
            return "bad device";
        case UartOpenStatus::kBusy:
            return "busy";
        case UartOpenStatus::kPermissionDenied:
            return "permission denied";
        case UartOpenStatus::kUnsupportedBaud:
            return "unsupported baud rate";
        case UartOpenStatus::kConfigFailed:
            return "configuration failed";
    }
    return "?";
}

bool termios_speed(int baud, unsigned int& speed) {
    struct Entry {
        int baud;
        speed_t speed;
    };
    static constexpr Entry kSpeeds[] = {
        {9600, B9600},       {19200, B19200},     {38400, B38400},     {57600, B57600},
        {115200, B115200},   {230400, B230400},   {460800, B460800},   {500000, B500000},
        {576000, B576000},   {921600, B921600},   {1000000, B1000000}, {1500000, B1500000},
        {2000000, B2000000}, {3000000, B3000000}, {4000000, B4000000},
    };
    for (const Entry& e : kSpeeds) {
        if (e.baud == baud) {
            speed = e.speed;
            return true;
        }
    }
    return false;
}

TermiosUart::~TermiosUart() { close(); }

void TermiosUart::close() {
    if (fd_ >= 0) {
        ::close(fd_);  // releases the flock too
        fd_ = -1;
    }
    low_latency_ = false;
}

UartOpenStatus TermiosUart::fail(UartOpenStatus status, const std::string& what, int error_number) {
    error_ = what;
    if (error_number != 0) error_ += std::string(": ") + std::strerror(error_number);
    close();
    return status;
}

UartOpenStatus TermiosUart::open(const TermiosUartOptions& options) {
    close();
    error_.clear();
    const std::string& dev = options.device;
    unsigned int speed = 0;
    if (!termios_speed(options.baud, speed)) {
        return fail(UartOpenStatus::kUnsupportedBaud,
                    dev + ": no termios speed for " + std::to_string(options.baud) + " baud", 0);
    }
    fd_ = ::open(dev.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    if (fd_ < 0) {
        const int e = errno;
        const UartOpenStatus s = (e == EACCES || e == EPERM) ? UartOpenStatus::kPermissionDenied
                                                             : UartOpenStatus::kBadDevice;
        return fail(s, "cannot open " + dev, e);
    }
    if (!::isatty(fd_)) return fail(UartOpenStatus::kBadDevice, dev + " is not a terminal", 0);
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
        const int e = errno;
        if (e == EWOULDBLOCK) {
            return fail(UartOpenStatus::kBusy,
                        dev + " is in use by another process (flock held): stop it first", 0);
        }
        return fail(UartOpenStatus::kConfigFailed, "flock " + dev, e);
    }
    termios tio{};
    if (::tcgetattr(fd_, &tio) != 0)
        return fail(UartOpenStatus::kConfigFailed, "tcgetattr " + dev, errno);
    ::cfmakeraw(&tio);
    tio.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | PARENB | CRTSCTS | CSIZE);
    tio.c_cflag |= CS8 | CLOCAL | CREAD;
    tio.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
    tio.c_cc[VMIN] = 0;
    tio.c_cc[VTIME] = 0;
    if (::cfsetispeed(&tio, speed) != 0 || ::cfsetospeed(&tio, speed) != 0) {
        return fail(UartOpenStatus::kUnsupportedBaud, "cfsetspeed " + dev, errno);
    }
    if (::tcsetattr(fd_, TCSANOW, &tio) != 0) {
        return fail(UartOpenStatus::kConfigFailed, "tcsetattr " + dev, errno);
    }
    ::tcflush(fd_, TCIOFLUSH);  // drop whatever queued up before we owned the port
    if (options.low_latency) {
        serial_struct serial{};
        if (::ioctl(fd_, TIOCGSERIAL, &serial) == 0) {
            serial.flags |= ASYNC_LOW_LATENCY;
            low_latency_ = ::ioctl(fd_, TIOCSSERIAL, &serial) == 0;
        }
    }
    return UartOpenStatus::kOk;
}

hal::UartTransfer TermiosUart::read(std::uint8_t* buffer, std::size_t capacity) {
    if (fd_ < 0) return {hal::UartStatus::kClosed, 0};
    if (capacity == 0) return {hal::UartStatus::kOk, 0};
    for (;;) {
        const ssize_t n = ::read(fd_, buffer, capacity);
        if (n > 0) return {hal::UartStatus::kOk, static_cast<std::size_t>(n)};
        if (n == 0) return {hal::UartStatus::kWouldBlock, 0};
        if (errno == EINTR) continue;
        if (errno == EAGAIN || errno == EWOULDBLOCK) return {hal::UartStatus::kWouldBlock, 0};
        if (errno == EIO || errno == ENXIO) return {hal::UartStatus::kClosed, 0};  // hang-up
        return {hal::UartStatus::kError, 0};
    }
}

hal::UartTransfer TermiosUart::write(const std::uint8_t* data, std::size_t length) {
    if (fd_ < 0) return {hal::UartStatus::kClosed, 0};
    if (length == 0) return {hal::UartStatus::kOk, 0};
    for (;;) {
        const ssize_t n = ::write(fd_, data, length);
        if (n >= 0) {
            return {n == 0 ? hal::UartStatus::kWouldBlock : hal::UartStatus::kOk,
                    static_cast<std::size_t>(n)};
        }
        if (errno == EINTR) continue;
        if (errno == EAGAIN || errno == EWOULDBLOCK) return {hal::UartStatus::kWouldBlock, 0};
        if (errno == EIO || errno == ENXIO) return {hal::UartStatus::kClosed, 0};
        return {hal::UartStatus::kError, 0};
    }
}

std::size_t TermiosUart::bytes_available() const {
    if (fd_ < 0) return 0;
    int n = 0;
    if (::ioctl(fd_, FIONREAD, &n) != 0 || n < 0) return 0;
    return static_cast<std::size_t>(n);
}

}  // namespace kestrel::platform
