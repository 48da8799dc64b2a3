#include "platform_linux/hil/pseudo_terminal.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>

namespace kestrel::hil {

PseudoTerminal::~PseudoTerminal() {
    if (!link_path_.empty()) ::unlink(link_path_.c_str());
    if (slave_ >= 0) ::close(slave_);
    if (master_ >= 0) ::close(master_);
}

bool PseudoTerminal::open(std::string& error) {
    master_ = ::posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    if (master_ < 0 || ::grantpt(master_) != 0 || ::unlockpt(master_) != 0) {
        error = std::string("cannot create a pseudo-terminal: ") + std::strerror(errno);
        return false;
    }
    char name[128];
    if (::ptsname_r(master_, name, sizeof name) != 0) {
        error = std::string("ptsname: ") + std::strerror(errno);
        return false;
    }
    slave_path_ = name;
    slave_ = ::open(name, O_RDWR | O_NOCTTY | O_CLOEXEC);
    if (slave_ < 0) {
        error = "cannot open " + slave_path_ + ": " + std::strerror(errno);
        return false;
    }
    termios t{};
    if (::tcgetattr(slave_, &t) != 0) {
        error = std::string("tcgetattr: ") + std::strerror(errno);
        return false;
    }
    ::cfmakeraw(&t);
    t.c_cc[VMIN] = 0;
    t.c_cc[VTIME] = 0;
    if (::tcsetattr(slave_, TCSANOW, &t) != 0) {
        error = std::string("tcsetattr: ") + std::strerror(errno);
        return false;
    }
    return true;
}

bool PseudoTerminal::make_link(const std::string& path, std::string& error) {
    struct stat st {};
    if (::lstat(path.c_str(), &st) == 0) {
        if (!S_ISLNK(st.st_mode)) {
            error = path + " exists and is not a symlink; not replacing it";
            return false;
        }
        ::unlink(path.c_str());
    }
    if (::symlink(slave_path_.c_str(), path.c_str()) != 0) {
        error = "cannot create the symlink " + path + ": " + std::strerror(errno);
        return false;
    }
    link_path_ = path;
    return true;
}

hal::UartTransfer PseudoTerminal::read(std::uint8_t* buffer, std::size_t capacity) {
    const ssize_t n = ::read(master_, buffer, capacity);
    if (n > 0) {
        read_ += static_cast<std::uint64_t>(n);
        return {hal::UartStatus::kOk, static_cast<std::size_t>(n)};
    }
    if (n < 0 && (errno == EAGAIN || errno == EINTR)) return {hal::UartStatus::kWouldBlock, 0};
    if (n < 0 && errno == EIO) return {hal::UartStatus::kWouldBlock, 0};  // no slave (cannot be)
    return {n == 0 ? hal::UartStatus::kWouldBlock : hal::UartStatus::kError, 0};
}

hal::UartTransfer PseudoTerminal::write(const std::uint8_t* data, std::size_t length) {
    const ssize_t n = ::write(master_, data, length);
    if (n >= 0) {
        written_ += static_cast<std::uint64_t>(n);
        return {hal::UartStatus::kOk, static_cast<std::size_t>(n)};
    }
    if (errno == EAGAIN || errno == EINTR) return {hal::UartStatus::kWouldBlock, 0};
    return {hal::UartStatus::kError, 0};
}

std::size_t PseudoTerminal::bytes_available() const {
    int n = 0;
    if (::ioctl(master_, FIONREAD, &n) != 0 || n < 0) return 0;
    return static_cast<std::size_t>(n);
}

bool PseudoTerminal::wait_received(std::uint64_t total, double timeout_s) const {
    const auto start = std::chrono::steady_clock::now();
    while (read_ + bytes_available() < total) {
        const double elapsed =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (elapsed > timeout_s) return false;
        pollfd p{master_, POLLIN, 0};
        (void)::poll(&p, 1, 1);
    }
    return true;
}

}  // namespace kestrel::hil
