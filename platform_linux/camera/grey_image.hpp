// A view of an 8-bit grey image (row-major, `stride` bytes per row) and the pixel-format
// conversions the capture sources need. The view owns nothing.
#pragma once

#include <cstddef>
#include <cstdint>

namespace kestrel::camera {

struct GreyImage {
    int width = 0;
    int height = 0;
    int stride = 0;  // bytes per row, >= width
    const std::uint8_t* pixels = nullptr;

    bool valid() const { return pixels != nullptr && width > 0 && height > 0 && stride >= width; }
};

// YUYV 4:2:2 (Y0 U Y1 V per pixel pair) -> grey by keeping the luma bytes. `src_stride` and
// `dst_stride` are in bytes; `width` must be even (V4L2 guarantees it for YUYV).
void yuyv_to_grey(const std::uint8_t* src, int src_stride, int width, int height, std::uint8_t* dst,
                  int dst_stride);

}  // namespace kestrel::camera
