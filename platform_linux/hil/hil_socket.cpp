#include "platform_linux/hil/hil_socket.hpp"

#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <thread>

namespace kestrel::hil {

namespace {

bool make_address(const std::string& path, sockaddr_un& address, std::string& error) {
    std::memset(&address, 0, sizeof address);
    address.sun_family = AF_UNIX;
    if (path.empty() || path.size() >= sizeof address.sun_path) {
        error = "HIL socket path `" + path + "` is empty or longer than " +
                std::to_string(sizeof address.sun_path - 1) + " characters";
        return false;
    }
    std::memcpy(address.sun_path, path.c_str(), path.size() + 1);
    return true;
}

std::string describe(const std::string& what, const std::string& path) {
    return what + " `" + path + "`: " + std::strerror(errno);
}

double seconds_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

int listen_at(const std::string& path, std::string& error) {
    sockaddr_un address;
    if (!make_address(path, address, error)) return -1;
    const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (fd < 0) {
        error = describe("socket", path);
        return -1;
    }
    ::unlink(path.c_str());
    if (::bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0 ||
        ::listen(fd, 1) != 0) {
        error = describe("cannot listen on", path);
        ::close(fd);
        return -1;
    }
    return fd;
}

int accept_within(int listen_fd, double timeout_s, std::string& error) {
    pollfd p{listen_fd, POLLIN, 0};
    const auto start = std::chrono::steady_clock::now();
    while (true) {
        const double left = timeout_s - seconds_since(start);
        if (left <= 0) {
            error = "no flight side connected within " + std::to_string(timeout_s) + " s";
            return -1;
        }
        const int r = ::poll(&p, 1, static_cast<int>(left * 1000) + 1);
        if (r < 0 && errno == EINTR) continue;
        if (r < 0) {
            error = std::string("poll: ") + std::strerror(errno);
            return -1;
        }
        if (r == 0) continue;
        const int fd = ::accept4(listen_fd, nullptr, nullptr, SOCK_CLOEXEC);
        if (fd >= 0) return fd;
        if (errno != EINTR && errno != EAGAIN) {
            error = std::string("accept: ") + std::strerror(errno);
            return -1;
        }
    }
}

int connect_within(const std::string& path, double timeout_s, std::string& error) {
    sockaddr_un address;
    if (!make_address(path, address, error)) return -1;
    const auto start = std::chrono::steady_clock::now();
    while (true) {
        const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
        if (fd < 0) {
            error = describe("socket", path);
            return -1;
        }
        if (::connect(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) == 0)
            return fd;
        const int e = errno;
        ::close(fd);
        if ((e != ENOENT && e != ECONNREFUSED) || seconds_since(start) > timeout_s) {
            errno = e;
            error = describe("cannot connect to the HIL host at", path);
            return -1;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
}

const char* to_string(Receive r) {
    switch (r) {
        case Receive::kMessage:
            return "message";
        case Receive::kTimeout:
            return "timeout";
        case Receive::kClosed:
            return "closed by the peer";
        case Receive::kInterrupted:
            return "interrupted";
        case Receive::kError:
            return "error";
    }
    return "?";
}

Channel::~Channel() { close(); }

void Channel::close() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
}

void Channel::reset(int fd) {
    close();
    fd_ = fd;
    decoder_ = StreamDecoder();
}

bool Channel::send(const std::vector<std::uint8_t>& bytes) {
    std::size_t done = 0;
    while (done < bytes.size()) {
        const ssize_t n = ::send(fd_, bytes.data() + done, bytes.size() - done, MSG_NOSIGNAL);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) return false;
        done += static_cast<std::size_t>(n);
    }
    bytes_sent_ += bytes.size();
    return true;
}

Receive Channel::receive(RawMessage& out, double timeout_s) {
    const auto start = std::chrono::steady_clock::now();
    while (true) {
        if (decoder_.next(out)) return Receive::kMessage;
        if (fd_ < 0) return Receive::kClosed;
        const double left = timeout_s - seconds_since(start);
        if (left <= 0) return Receive::kTimeout;
        pollfd p{fd_, POLLIN, 0};
        const int r = ::poll(&p, 1, static_cast<int>(left * 1000) + 1);
        if (r < 0) return errno == EINTR ? Receive::kInterrupted : Receive::kError;
        if (r == 0) continue;
        const ssize_t n = ::recv(fd_, chunk_.data(), chunk_.size(), 0);
        if (n < 0 && errno == EINTR) return Receive::kInterrupted;
        if (n < 0) return Receive::kError;
        if (n == 0) return decoder_.next(out) ? Receive::kMessage : Receive::kClosed;
        bytes_received_ += static_cast<std::uint64_t>(n);
        decoder_.feed(chunk_.data(), static_cast<std::size_t>(n));
    }
}

}  // namespace kestrel::hil
