#include "platform_linux/camera/depth_file.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>

namespace kestrel::camera {
namespace {

constexpr char kMagic[8] = {'K', 'D', 'E', 'P', 'T', 'H', '0', '1'};
constexpr std::uint32_t kVersion = 1;
constexpr std::size_t kHeaderBytes = 8 + 4 * 4 + 8 * 4 + 8 * 12;
constexpr int kMaxSide = 8192;

void put_u32(std::uint8_t*& p, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) *p++ = static_cast<std::uint8_t>(v >> (8 * i));
}
void put_u64(std::uint8_t*& p, std::uint64_t v) {
    for (int i = 0; i < 8; ++i) *p++ = static_cast<std::uint8_t>(v >> (8 * i));
}
void put_f64(std::uint8_t*& p, double v) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &v, sizeof bits);
    put_u64(p, bits);
}
std::uint32_t get_u32(const std::uint8_t*& p) {
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(*p++) << (8 * i);
    return v;
}
std::uint64_t get_u64(const std::uint8_t*& p) {
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(*p++) << (8 * i);
    return v;
}
double get_f64(const std::uint8_t*& p) {
    const std::uint64_t bits = get_u64(p);
    double v = 0.0;
    std::memcpy(&v, &bits, sizeof v);
    return v;
}

}  // namespace

bool DepthFileWriter::open(const std::string& path, const DepthFileHeader& header) {
    close();
    error_.clear();
    if (header.width <= 0 || header.height <= 0 || header.width > kMaxSide ||
        header.height > kMaxSide) {
        error_ = path + ": bad frame size";
        return false;
    }
    file_ = std::fopen(path.c_str(), "wb");
    if (file_ == nullptr) {
        error_ = path + ": cannot create (" + std::strerror(errno) + ")";
        return false;
    }
    header_ = header;
    std::uint8_t bytes[kHeaderBytes];
    std::uint8_t* p = bytes;
    std::memcpy(p, kMagic, sizeof kMagic);
    p += sizeof kMagic;
    put_u32(p, kVersion);
    put_u32(p, static_cast<std::uint32_t>(header.width));
    put_u32(p, static_cast<std::uint32_t>(header.height));
    put_u32(p, 0);
    for (double v :
         {header.intrinsics.fx, header.intrinsics.fy, header.intrinsics.cx, header.intrinsics.cy}) {
        put_f64(p, v);
    }
    const Eigen::Matrix<double, 3, 4> m = header.camera_to_body.matrix().topRows<3>();
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 4; ++c) put_f64(p, m(r, c));
    }
    scratch_.resize(8 + 2 * static_cast<std::size_t>(header.width * header.height));
    if (std::fwrite(bytes, 1, kHeaderBytes, file_) != kHeaderBytes) {
        error_ = "write failed";
        return false;
    }
    return true;
}

bool DepthFileWriter::write(Timestamp stamp, const std::uint16_t* depth_mm, int row_stride) {
    if (file_ == nullptr || depth_mm == nullptr) return false;
    const int stride = row_stride > 0 ? row_stride : header_.width;
    std::uint8_t* p = scratch_.data();
    put_u64(p, static_cast<std::uint64_t>(stamp.us()));
    for (int row = 0; row < header_.height; ++row) {
        const std::uint16_t* in = depth_mm + static_cast<std::ptrdiff_t>(row) * stride;
        for (int col = 0; col < header_.width; ++col) {
            *p++ = static_cast<std::uint8_t>(in[col] & 0xff);
            *p++ = static_cast<std::uint8_t>(in[col] >> 8);
        }
    }
    if (std::fwrite(scratch_.data(), 1, scratch_.size(), file_) != scratch_.size()) {
        error_ = "write failed";
        return false;
    }
    return true;
}

bool DepthFileWriter::close() {
    if (file_ == nullptr) return true;
    const bool ok = std::fclose(file_) == 0;
    file_ = nullptr;
    return ok;
}

DepthFileSource::~DepthFileSource() {
    if (file_ != nullptr) std::fclose(file_);
}

bool DepthFileSource::open(const std::string& path) {
    if (file_ != nullptr) std::fclose(file_);
    error_.clear();
    at_end_ = false;
    file_ = std::fopen(path.c_str(), "rb");
    if (file_ == nullptr) {
        error_ = path + ": cannot open depth recording (" + std::strerror(errno) + ")";
        return false;
    }
    if (!read_header(path)) {
        std::fclose(file_);
        file_ = nullptr;
        return false;
    }
    return true;
}

bool DepthFileSource::read_header(const std::string& path) {
    std::uint8_t bytes[kHeaderBytes];
    if (std::fread(bytes, 1, kHeaderBytes, file_) != kHeaderBytes ||
        std::memcmp(bytes, kMagic, sizeof kMagic) != 0) {
        error_ = path + ": not a Kestrel depth recording (bad magic or short header)";
        return false;
    }
    const std::uint8_t* p = bytes + sizeof kMagic;
    const std::uint32_t version = get_u32(p);
    const std::uint32_t width = get_u32(p);
    const std::uint32_t height = get_u32(p);
    (void)get_u32(p);
    if (version != kVersion) {
        error_ = path + ": unsupported depth recording version " + std::to_string(version);
        return false;
    }
    if (width == 0 || height == 0 || width > kMaxSide || height > kMaxSide) {
        error_ = path + ": bad frame size in header";
        return false;
    }
    header_.width = static_cast<int>(width);
    header_.height = static_cast<int>(height);
    header_.intrinsics.fx = get_f64(p);
    header_.intrinsics.fy = get_f64(p);
    header_.intrinsics.cx = get_f64(p);
    header_.intrinsics.cy = get_f64(p);
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 4; ++c) m(r, c) = get_f64(p);
    }
    if (!m.allFinite()) {
        error_ = path + ": non-finite extrinsic in header";
        return false;
    }
    header_.camera_to_body.matrix() = m;
    raw_.resize(8 + 2 * static_cast<std::size_t>(width * height));
    depth_.resize(static_cast<std::size_t>(width * height));
    return true;
}

bool DepthFileSource::poll(map::DepthFrame& out) {
    if (file_ == nullptr || at_end_) return false;
    if (std::fread(raw_.data(), 1, raw_.size(), file_) != raw_.size()) {
        at_end_ = true;
        return false;
    }
    const std::uint8_t* p = raw_.data();
    const auto stamp_us = static_cast<std::int64_t>(get_u64(p));
    for (std::size_t i = 0; i < depth_.size(); ++i, p += 2) {
        depth_[i] = static_cast<std::uint16_t>(p[0] | (p[1] << 8));
    }
    out.stamp = Timestamp::from_us(stamp_us);
    out.width = header_.width;
    out.height = header_.height;
    out.row_stride = header_.width;
    out.depth_mm = depth_.data();
    out.intrinsics = header_.intrinsics;
    out.camera_to_body = header_.camera_to_body;
    return true;
}

}  // namespace kestrel::camera
