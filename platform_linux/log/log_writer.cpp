#include "platform_linux/log/log_writer.hpp"

#include <cerrno>
#include <cstring>

#include "platform_linux/common/crc32.hpp"

namespace kestrel::flightlog {

namespace {
constexpr std::size_t kStdioBuffer = 1u << 20;
constexpr std::size_t kBudgetRecordBytes = kRecordOverhead + 8;
constexpr std::size_t kEndRecordBytes = kRecordOverhead + 8;
}  // namespace

bool LogWriter::open(const std::string& path, const LogHeader& header, std::uint64_t budget_bytes,
                     hal::Log* log) {
    close();
    log_ = log;
    budget_ = budget_bytes;
    bytes_ = 0;
    records_ = 0;
    stopped_ = budget_reached_ = write_failed_ = false;
    file_ = std::fopen(path.c_str(), "wb");
    if (file_ == nullptr) {
        error_ = "cannot create " + path + ": " + std::strerror(errno);
        return false;
    }
    stdio_buffer_.resize(kStdioBuffer);
    std::setvbuf(file_, stdio_buffer_.data(), _IOFBF, stdio_buffer_.size());
    payload_.reserve(kMaxPayload);  // the one allocation: every record is built in it

    std::uint8_t file_header[kFileHeaderLength] = {};
    std::memcpy(file_header, kMagic, sizeof kMagic);
    file_header[8] = static_cast<std::uint8_t>(kVersion & 0xFF);
    file_header[9] = static_cast<std::uint8_t>(kVersion >> 8);
    if (std::fwrite(file_header, 1, sizeof file_header, file_) != sizeof file_header) {
        error_ = "cannot write " + path;
        write_failed_ = true;
    }
    bytes_ += sizeof file_header;
    ByteWriter w(begin_record());
    encode_header(w, header);
    put_record(RecordType::kHeader, payload_.data(), payload_.size());
    if (write_failed_) {
        error_ = "cannot write " + path + ": " + std::strerror(errno);
        std::fclose(file_);
        file_ = nullptr;
        return false;
    }
    return true;
}

void LogWriter::commit(RecordType type) {
    if (!recording()) return;
    const std::uint64_t size = kRecordOverhead + payload_.size();
    if (payload_.size() > kMaxPayload ||
        bytes_ + size + kBudgetRecordBytes + kEndRecordBytes > budget_) {
        std::uint8_t at[8];
        std::memcpy(at, &bytes_, 8);
        put_record(RecordType::kBudgetReached, at, sizeof at);
        stopped_ = true;
        budget_reached_ = true;
        char message[128];
        std::snprintf(message, sizeof message,
                      "flight log: byte budget of %llu reached, recording stopped",
                      static_cast<unsigned long long>(budget_));
        warn(message);
        return;
    }
    put_record(type, payload_.data(), payload_.size());
}

void LogWriter::put_record(RecordType type, const std::uint8_t* payload, std::size_t length) {
    std::uint8_t head[5];
    head[0] = static_cast<std::uint8_t>(type);
    const auto n = static_cast<std::uint32_t>(length);
    std::memcpy(head + 1, &n, 4);
    std::uint32_t crc = platform::crc32(head, sizeof head);
    crc = platform::crc32(payload, length, crc);
    std::uint8_t tail[4];
    std::memcpy(tail, &crc, 4);
    bool ok = std::fwrite(head, 1, sizeof head, file_) == sizeof head;
    ok = ok && (length == 0 || std::fwrite(payload, 1, length, file_) == length);
    ok = ok && std::fwrite(tail, 1, sizeof tail, file_) == sizeof tail;
    bytes_ += kRecordOverhead + length;
    ++records_;
    if (!ok && !write_failed_) {
        write_failed_ = true;
        stopped_ = true;
        error_ = std::string("write failed: ") + std::strerror(errno);
        warn("flight log: write failed, recording stopped");
    }
}

void LogWriter::close() {
    if (file_ == nullptr) return;
    if (!write_failed_) {
        std::uint8_t count[8];
        std::memcpy(count, &records_, 8);
        put_record(RecordType::kEnd, count, sizeof count);
    }
    if (std::fclose(file_) != 0 && !write_failed_) {
        write_failed_ = true;
        error_ = std::string("close failed: ") + std::strerror(errno);
    }
    file_ = nullptr;
}

void LogWriter::warn(const char* message) {
    if (log_ != nullptr)
        log_->write(hal::LogLevel::kWarning, message);
    else
        std::fprintf(stderr, "warning: %s\n", message);
}

}  // namespace kestrel::flightlog
