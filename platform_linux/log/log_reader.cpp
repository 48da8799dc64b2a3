#include "platform_linux/log/log_reader.hpp"

#include <cerrno>
#include <cstring>

#include "platform_linux/common/crc32.hpp"

namespace kestrel::flightlog {

const char* to_string(ReadStatus status) {
    switch (status) {
        case ReadStatus::kOk:
            return "ok";
        case ReadStatus::kEnd:
            return "end";
        case ReadStatus::kTruncated:
            return "truncated";
        case ReadStatus::kBadType:
            return "bad record type";
        case ReadStatus::kBadLength:
            return "bad record length";
        case ReadStatus::kBadCrc:
            return "CRC mismatch";
        case ReadStatus::kBadPayload:
            return "bad payload";
        case ReadStatus::kIoError:
            return "I/O error";
    }
    return "?";
}

LogReader::~LogReader() {
    if (file_ != nullptr) std::fclose(file_);
}

ReadStatus LogReader::fail(ReadStatus status, std::uint64_t offset, const std::string& what) {
    status_ = status;
    error_offset_ = offset;
    error_ = "offset " + std::to_string(offset) + ": " + what;
    return status;
}

bool LogReader::open(const std::string& path) {
    file_ = std::fopen(path.c_str(), "rb");
    if (file_ == nullptr) {
        fail(ReadStatus::kIoError, 0, "cannot open " + path + ": " + std::strerror(errno));
        return false;
    }
    stdio_buffer_.resize(1u << 20);
    std::setvbuf(file_, stdio_buffer_.data(), _IOFBF, stdio_buffer_.size());
    std::uint8_t head[kFileHeaderLength];
    if (std::fread(head, 1, sizeof head, file_) != sizeof head) {
        fail(ReadStatus::kTruncated, 0, "the file is shorter than a flight-log header");
        return false;
    }
    if (std::memcmp(head, kMagic, sizeof kMagic) != 0) {
        fail(ReadStatus::kBadType, 0, "not a Kestrel flight log (bad magic)");
        return false;
    }
    const unsigned version = head[8] | (head[9] << 8);
    if (version != kVersion) {
        fail(ReadStatus::kBadType, 8,
             "format version " + std::to_string(version) + ", this build reads version " +
                 std::to_string(kVersion));
        return false;
    }
    offset_ = kFileHeaderLength;
    Record r;
    r.payload.reserve(kMaxPayload);
    if (read_record(r) != ReadStatus::kOk) {
        error_ = "header record: " + error_;
        return false;
    }
    ByteReader br = r.reader();
    if (r.type != RecordType::kHeader || !decode_header(br, header_)) {
        fail(ReadStatus::kBadPayload, r.offset, "the header record does not decode");
        return false;
    }
    return true;
}

ReadStatus LogReader::read_record(Record& out) {
    if (status_ != ReadStatus::kOk) return status_;
    const std::uint64_t at = offset_;
    std::uint8_t head[5];
    const std::size_t got = std::fread(head, 1, sizeof head, file_);
    if (got == 0 && std::feof(file_))
        return fail(ReadStatus::kTruncated, at, "the file ends without an end record (truncated)");
    if (got != sizeof head)
        return fail(ReadStatus::kTruncated, at, "the file ends inside a record header (truncated)");
    if (!is_known(head[0]))
        return fail(ReadStatus::kBadType, at, "unknown record type " + std::to_string(head[0]));
    std::uint32_t length = 0;
    std::memcpy(&length, head + 1, 4);
    if (length > kMaxPayload)
        return fail(ReadStatus::kBadLength, at + 1,
                    "record length " + std::to_string(length) + " over the maximum");
    out.payload.resize(length);
    std::uint8_t tail[4];
    if ((length > 0 && std::fread(out.payload.data(), 1, length, file_) != length) ||
        std::fread(tail, 1, sizeof tail, file_) != sizeof tail) {
        return fail(ReadStatus::kTruncated, at,
                    std::string("the file ends inside a ") +
                        to_string(static_cast<RecordType>(head[0])) + " record (truncated)");
    }
    std::uint32_t crc = platform::crc32(head, sizeof head);
    crc = platform::crc32(out.payload.data(), length, crc);
    std::uint32_t stored = 0;
    std::memcpy(&stored, tail, 4);
    if (crc != stored) {
        return fail(ReadStatus::kBadCrc, at,
                    std::string("CRC mismatch in a ") +
                        to_string(static_cast<RecordType>(head[0])) + " record of " +
                        std::to_string(length) + " bytes");
    }
    out.type = static_cast<RecordType>(head[0]);
    out.offset = at;
    out.index = records_++;
    offset_ = at + kRecordOverhead + length;
    return ReadStatus::kOk;
}

ReadStatus LogReader::next(Record& out) {
    const ReadStatus s = read_record(out);
    if (s != ReadStatus::kOk) return s;
    if (out.type == RecordType::kHeader)
        return fail(ReadStatus::kBadType, out.offset, "a second header record");
    if (out.type == RecordType::kBudgetReached) budget_reached_ = true;
    if (out.type == RecordType::kEnd) {
        status_ = ReadStatus::kEnd;
        return ReadStatus::kEnd;
    }
    return ReadStatus::kOk;
}

}  // namespace kestrel::flightlog
