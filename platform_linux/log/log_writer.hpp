// Writes a flight log: buffered stdio, one preallocated record buffer, a byte budget. When the
// next record would pass the budget, a kBudgetReached record is written instead, a warning goes
// to hal::Log (or stderr) once, and recording stops: replay needs the beginning of a flight.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "hal/log.hpp"
#include "platform_linux/log/log_format.hpp"

namespace kestrel::flightlog {

inline constexpr std::uint64_t kDefaultBudgetBytes = 512ull << 20;

class LogWriter {
  public:
    LogWriter() = default;
    ~LogWriter() { close(); }
    LogWriter(const LogWriter&) = delete;
    LogWriter& operator=(const LogWriter&) = delete;

    // Creates `path` and writes the file header; false with error() on failure.
    bool open(const std::string& path, const LogHeader& header,
              std::uint64_t budget_bytes = kDefaultBudgetBytes, hal::Log* log = nullptr);
    // Writes kEnd and closes; also done by the destructor.
    void close();

    // The record being built: clear, fill with a ByteWriter over payload(), then commit().
    std::vector<std::uint8_t>& begin_record() {
        payload_.clear();
        return payload_;
    }
    void commit(RecordType type);

    bool recording() const { return file_ != nullptr && !stopped_; }
    bool budget_reached() const { return budget_reached_; }
    bool failed() const { return write_failed_; }
    const std::string& error() const { return error_; }
    std::uint64_t bytes() const { return bytes_; }
    std::uint64_t records() const { return records_; }
    std::uint64_t budget() const { return budget_; }

  private:
    void put_record(RecordType type, const std::uint8_t* payload, std::size_t length);
    void warn(const char* message);

    std::FILE* file_ = nullptr;
    std::vector<char> stdio_buffer_;
    std::vector<std::uint8_t> payload_;
    std::uint64_t budget_ = kDefaultBudgetBytes;
    std::uint64_t bytes_ = 0;
    std::uint64_t records_ = 0;
    bool stopped_ = false;
    bool budget_reached_ = false;
    bool write_failed_ = false;
    hal::Log* log_ = nullptr;
    std::string error_;
};

}  // namespace kestrel::flightlog
