// Little-endian byte encoding for Kestrel's own wire and file formats (the HIL socket
// protocol, the flight log): one writer and one reader, bounds-checked.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "base/time.hpp"

namespace kestrel::platform {

// Little-endian encoding into a byte vector whose capacity is reserved up front.
class ByteWriter {
  public:
    explicit ByteWriter(std::vector<std::uint8_t>& out) : out_(out) {}
    void u8(std::uint8_t v) { out_.push_back(v); }
    void u16(std::uint16_t v) { put(&v, 2); }
    void u32(std::uint32_t v) { put(&v, 4); }
    void u64(std::uint64_t v) { put(&v, 8); }
    void i32(std::int32_t v) { put(&v, 4); }
    void i64(std::int64_t v) { put(&v, 8); }
    void f64(double v) { put(&v, 8); }
    void time(Timestamp t) { i64(t.us()); }
    void vec3(const Eigen::Vector3d& v) {
        for (int i = 0; i < 3; ++i) f64(v[i]);
    }
    void quat(const Eigen::Quaterniond& q) {
        f64(q.w());
        f64(q.x());
        f64(q.y());
        f64(q.z());
    }
    void iso(const Eigen::Isometry3d& t);   // the 3 x 4 matrix
    void pose(const Eigen::Isometry3d& p);  // translation, then the unit quaternion
    void str(const std::string& s);
    // Host byte order: every supported board (x86_64, Arm) is little-endian.
    void put(const void* p, std::size_t n);

  private:
    std::vector<std::uint8_t>& out_;
};

// Decoding; reading past the end sets failed() and yields zeros.
class ByteReader {
  public:
    ByteReader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
    std::uint8_t u8() { return get<std::uint8_t>(); }
    std::uint16_t u16() { return get<std::uint16_t>(); }
    std::uint32_t u32() { return get<std::uint32_t>(); }
    std::uint64_t u64() { return get<std::uint64_t>(); }
    std::int32_t i32() { return get<std::int32_t>(); }
    std::int64_t i64() { return get<std::int64_t>(); }
    double f64() { return get<double>(); }
    Timestamp time() { return Timestamp::from_us(i64()); }
    Eigen::Vector3d vec3() {
        Eigen::Vector3d v;
        for (int i = 0; i < 3; ++i) v[i] = f64();
        return v;
    }
    Eigen::Quaterniond quat() {
        const double w = f64(), x = f64(), y = f64(), z = f64();
        return Eigen::Quaterniond(w, x, y, z);
    }
    Eigen::Isometry3d iso();
    // A pose with a finite translation and a unit quaternion (within 1e-6), else failed().
    Eigen::Isometry3d pose();
    std::string str();
    const std::uint8_t* take(std::size_t n);  // n bytes in place, or nullptr
    bool failed() const { return failed_; }
    bool at_end() const { return pos_ == size_; }
    std::size_t remaining() const { return size_ - pos_; }

  private:
    template <typename T>
    T get() {
        T v{};
        if (size_ - pos_ < sizeof(T)) {
            failed_ = true;
            pos_ = size_;
            return v;
        }
        std::memcpy(&v, data_ + pos_, sizeof(T));
        pos_ += sizeof(T);
        return v;
    }
    const std::uint8_t* data_;
    std::size_t size_;
    std::size_t pos_ = 0;
    bool failed_ = false;
};

}  // namespace kestrel::platform
