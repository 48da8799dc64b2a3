// The HIL socket: a Unix-domain stream socket carrying hil_protocol frames. The host listens,
// the flight side connects. Blocking sends, receives with a wall-clock timeout.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "platform_linux/hil/hil_protocol.hpp"

namespace kestrel::hil {

// A listening socket at `path` (an old socket file there is replaced); -1 and `error` on failure.
int listen_at(const std::string& path, std::string& error);
// Waits up to `timeout_s` for a connection; -1 and `error` on timeout or failure.
int accept_within(int listen_fd, double timeout_s, std::string& error);
// Connects to `path`, retrying until `timeout_s` (the host may still be starting).
int connect_within(const std::string& path, double timeout_s, std::string& error);

enum class Receive : std::uint8_t { kMessage, kTimeout, kClosed, kInterrupted, kError };
const char* to_string(Receive r);

class Channel {
  public:
    explicit Channel(int fd = -1) : fd_(fd) {}
    ~Channel();
    Channel(const Channel&) = delete;
    Channel& operator=(const Channel&) = delete;

    bool is_open() const { return fd_ >= 0; }
    int fd() const { return fd_; }
    void close();
    // Closes the current socket and takes `fd` with a fresh decoder.
    void reset(int fd);
    // Writes every byte (blocking); false when the peer is gone.
    bool send(const std::vector<std::uint8_t>& bytes);
    // The next frame; waits at most `timeout_s` for it. kInterrupted: a signal arrived (the
    // caller checks its flag and calls again).
    Receive receive(RawMessage& out, double timeout_s);
    const DecoderCounters& counters() const { return decoder_.counters(); }
    std::uint64_t bytes_sent() const { return bytes_sent_; }
    std::uint64_t bytes_received() const { return bytes_received_; }

  private:
    int fd_;
    StreamDecoder decoder_;
    std::vector<std::uint8_t> chunk_ = std::vector<std::uint8_t>(65536);
    std::uint64_t bytes_sent_ = 0;
    std::uint64_t bytes_received_ = 0;
};

}  // namespace kestrel::hil
