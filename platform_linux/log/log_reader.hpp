// Reads a flight log record by record. It stops at the first bad record (short read, unknown
// type, oversized length, CRC mismatch) and says where and what, so the intact prefix can
// still be used.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "platform_linux/log/log_format.hpp"

namespace kestrel::flightlog {

enum class ReadStatus : std::uint8_t {
    kOk,          // a record was read
    kEnd,         // the clean end record was read
    kTruncated,   // the file ends inside a record or before the end record
    kBadType,     // unknown record type
    kBadLength,   // a length over the format's maximum
    kBadCrc,      // CRC mismatch
    kBadPayload,  // a record whose payload does not decode
    kIoError,
};
const char* to_string(ReadStatus status);

struct Record {
    RecordType type = RecordType::kEnd;
    std::uint64_t index = 0;   // 0 = the header record
    std::uint64_t offset = 0;  // of its type byte in the file
    std::vector<std::uint8_t> payload;
    ByteReader reader() const { return ByteReader(payload.data(), payload.size()); }
};

class LogReader {
  public:
    LogReader() = default;
    ~LogReader();
    LogReader(const LogReader&) = delete;
    LogReader& operator=(const LogReader&) = delete;

    // Opens the file and reads its header; false with error() when the file is unusable.
    bool open(const std::string& path);
    const LogHeader& header() const { return header_; }

    // The next record into `out` (its payload buffer is reused). After anything but kOk the
    // reader stays at that status; error() describes it with the file offset.
    ReadStatus next(Record& out);
    ReadStatus status() const { return status_; }
    const std::string& error() const { return error_; }
    std::uint64_t error_offset() const { return error_offset_; }
    std::uint64_t records() const { return records_; }  // read so far, header included
    bool budget_reached() const { return budget_reached_; }

  private:
    ReadStatus fail(ReadStatus status, std::uint64_t offset, const std::string& what);
    ReadStatus read_record(Record& out);

    std::FILE* file_ = nullptr;
    std::vector<char> stdio_buffer_;
    LogHeader header_;
    ReadStatus status_ = ReadStatus::kOk;
    std::string error_;
    std::uint64_t offset_ = 0;
    std::uint64_t error_offset_ = 0;
    std::uint64_t records_ = 0;
    bool budget_reached_ = false;
};

}  // namespace kestrel::flightlog
