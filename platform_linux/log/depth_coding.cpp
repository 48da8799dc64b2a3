#include "platform_linux/log/depth_coding.hpp"

namespace kestrel::flightlog {

namespace {
constexpr std::uint8_t kDepthEscape = 0x80;  // -128: a full u16 value follows
}  // namespace

void encode_depth_frame(ByteWriter& w, bool has, const map::DepthFrame& f, int pixel_skip) {
    w.u8(has ? 1 : 0);
    if (!has) return;
    w.time(f.stamp);
    w.i32(f.width);
    w.i32(f.height);
    w.i32(pixel_skip);
    w.f64(f.intrinsics.fx);
    w.f64(f.intrinsics.fy);
    w.f64(f.intrinsics.cx);
    w.f64(f.intrinsics.cy);
    w.iso(f.camera_to_body);
    w.vec3(f.body.position);
    w.quat(f.body.orientation);
    w.u8(f.target.enabled ? 1 : 0);
    w.vec3(f.target.center);
    w.f64(f.target.radius);
    w.f64(f.target.height);
    const bool pixels = f.depth_mm != nullptr && f.width > 0 && f.height > 0;
    w.u8(pixels ? 1 : 0);
    if (!pixels) return;
    const int stride = f.row_stride == 0 ? f.width : f.row_stride;
    // Runs over the sampled pixels in row-major order: [zeros u16][literals u16][values], each
    // value a delta to the previous non-zero pixel as one signed byte, or kEscape + u16.
    std::uint32_t zeros = 0;
    std::uint8_t coded[256 * 3];
    std::size_t coded_bytes = 0;
    std::uint16_t literals = 0;
    int previous = 0;
    const auto flush = [&]() {
        while (zeros > 0xFFFFu) {
            w.u16(0xFFFFu);
            w.u16(0);
            zeros -= 0xFFFFu;
        }
        w.u16(static_cast<std::uint16_t>(zeros));
        w.u16(literals);
        w.put(coded, coded_bytes);
        zeros = 0;
        literals = 0;
        coded_bytes = 0;
    };
    for (int v = 0; v < f.height; v += pixel_skip) {
        const std::uint16_t* row = f.depth_mm + static_cast<std::ptrdiff_t>(v) * stride;
        for (int u = 0; u < f.width; u += pixel_skip) {
            const std::uint16_t mm = row[u];
            if (mm == 0) {
                if (literals > 0) flush();
                ++zeros;
                continue;
            }
            if (literals == 256) flush();
            const int delta = static_cast<int>(mm) - previous;
            if (delta >= -127 && delta <= 127) {
                coded[coded_bytes++] = static_cast<std::uint8_t>(static_cast<std::int8_t>(delta));
            } else {
                coded[coded_bytes++] = kDepthEscape;
                coded[coded_bytes++] = static_cast<std::uint8_t>(mm & 0xFFu);
                coded[coded_bytes++] = static_cast<std::uint8_t>(mm >> 8);
            }
            ++literals;
            previous = mm;
        }
    }
    if (zeros > 0 || literals > 0) flush();
}

bool decode_depth_frame(ByteReader& r, bool& has, map::DepthFrame& f,
                        std::vector<std::uint16_t>& pixels) {
    has = r.u8() != 0;
    if (!has) return !r.failed();
    f = map::DepthFrame{};
    f.stamp = r.time();
    f.width = r.i32();
    f.height = r.i32();
    const int skip = r.i32();
    f.intrinsics.fx = r.f64();
    f.intrinsics.fy = r.f64();
    f.intrinsics.cx = r.f64();
    f.intrinsics.cy = r.f64();
    f.camera_to_body = r.iso();
    f.body.position = r.vec3();
    f.body.orientation = r.quat();
    f.target.enabled = r.u8() != 0;
    f.target.center = r.vec3();
    f.target.radius = r.f64();
    f.target.height = r.f64();
    const bool has_pixels = r.u8() != 0;
    if (r.failed()) return false;
    if (!has_pixels) {
        f.depth_mm = nullptr;
        return r.at_end();
    }
    if (f.width <= 0 || f.height <= 0 || skip < 1 || f.width > 16384 || f.height > 16384)
        return false;
    const std::size_t n = static_cast<std::size_t>(f.width) * static_cast<std::size_t>(f.height);
    pixels.assign(n, 0);  // keeps its capacity: no allocation once the largest frame was seen
    const std::size_t cols = static_cast<std::size_t>((f.width + skip - 1) / skip);
    const std::size_t rows = static_cast<std::size_t>((f.height + skip - 1) / skip);
    const std::size_t samples = cols * rows;
    std::size_t k = 0;
    int previous = 0;
    while (k < samples) {
        const std::size_t zeros = r.u16();
        const std::size_t literals = r.u16();
        if (r.failed() || k + zeros + literals > samples) return false;
        k += zeros;
        for (std::size_t i = 0; i < literals; ++i, ++k) {
            const std::uint8_t code = r.u8();
            int value = 0;
            if (code == kDepthEscape) {
                const int lo = r.u8();
                value = lo | (r.u8() << 8);
            } else {
                value = previous + static_cast<std::int8_t>(code);
            }
            if (value <= 0 || value > 0xFFFF) return false;
            previous = value;
            const std::size_t u = (k % cols) * static_cast<std::size_t>(skip);
            const std::size_t v = (k / cols) * static_cast<std::size_t>(skip);
            pixels[v * static_cast<std::size_t>(f.width) + u] = static_cast<std::uint16_t>(value);
        }
    }
    f.depth_mm = pixels.data();
    f.row_stride = f.width;
    return !r.failed() && r.at_end();
}

}  // namespace kestrel::flightlog
