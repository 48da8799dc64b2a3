// The HIL host's serial port: a pseudo-terminal whose master the host reads and writes as the
// flight controller's UART, and whose slave the flight side opens like any serial device.
// The slave is set raw (a fresh pty echoes input and turns \n into \r\n, corrupting MAVLink) and
// kept open by the host for its whole life (reading the master fails with EIO while no slave
// is open, e.g. before kestrel_flight starts or between two runs). The host never reads the
// slave itself.
#pragma once

#include <cstdint>
#include <string>

#include "hal/uart.hpp"

namespace kestrel::hil {

class PseudoTerminal final : public hal::Uart {
  public:
    PseudoTerminal() = default;
    ~PseudoTerminal();
    PseudoTerminal(const PseudoTerminal&) = delete;
    PseudoTerminal& operator=(const PseudoTerminal&) = delete;

    // posix_openpt / grantpt / unlockpt, master non-blocking, slave opened and set raw.
    bool open(std::string& error);
    // A symlink at `path` to the slave (an existing symlink there is replaced, nothing else).
    bool make_link(const std::string& path, std::string& error);
    const std::string& slave_path() const { return slave_path_; }
    int master_fd() const { return master_; }

    hal::UartTransfer read(std::uint8_t* buffer, std::size_t capacity) override;
    hal::UartTransfer write(const std::uint8_t* data, std::size_t length) override;
    std::size_t bytes_available() const override;

    // Waits until `total` bytes have been read or are waiting; false after `timeout_s`.
    bool wait_received(std::uint64_t total, double timeout_s) const;
    std::uint64_t bytes_read() const { return read_; }
    std::uint64_t bytes_written() const { return written_; }

  private:
    int master_ = -1;
    int slave_ = -1;
    std::string slave_path_;
    std::string link_path_;
    std::uint64_t read_ = 0;
    std::uint64_t written_ = 0;
};

}  // namespace kestrel::hil
