#include "platform_linux/common/byte_codec.hpp"

#include <cmath>

namespace kestrel::platform {

void ByteWriter::put(const void* p, std::size_t n) {
    if (n == 0) return;
    const std::size_t at = out_.size();
    out_.resize(at + n);
    std::memcpy(out_.data() + at, p, n);
}

void ByteWriter::iso(const Eigen::Isometry3d& t) {
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 4; ++c) f64(t.matrix()(r, c));
}
void ByteWriter::str(const std::string& s) {
    u32(static_cast<std::uint32_t>(s.size()));
    put(s.data(), s.size());
}

void ByteWriter::pose(const Eigen::Isometry3d& p) {
    vec3(p.translation());
    quat(Eigen::Quaterniond(p.rotation()));
}

Eigen::Isometry3d ByteReader::pose() {
    const Eigen::Vector3d t = vec3();
    const Eigen::Quaterniond q = quat();
    if (!t.allFinite() || !q.coeffs().allFinite() || std::abs(q.norm() - 1.0) > 1e-6) {
        failed_ = true;
        pos_ = size_;
    }
    Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
    if (!failed_) {
        p.linear() = q.normalized().toRotationMatrix();
        p.translation() = t;
    }
    return p;
}

Eigen::Isometry3d ByteReader::iso() {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 4; ++c) t.matrix()(r, c) = f64();
    return t;
}
std::string ByteReader::str() {
    const std::uint32_t n = u32();
    const std::uint8_t* p = take(n);
    return p != nullptr ? std::string(reinterpret_cast<const char*>(p), n) : std::string();
}
const std::uint8_t* ByteReader::take(std::size_t n) {
    if (size_ - pos_ < n) {
        failed_ = true;
        pos_ = size_;
        return nullptr;
    }
    const std::uint8_t* p = data_ + pos_;
    pos_ += n;
    return p;
}

}  // namespace kestrel::platform
