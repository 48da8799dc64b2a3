#include "platform_linux/camera/grey_image.hpp"

namespace kestrel::camera {

void yuyv_to_grey(const std::uint8_t* src, int src_stride, int width, int height, std::uint8_t* dst,
                  int dst_stride) {
    for (int row = 0; row < height; ++row) {
        const std::uint8_t* in = src + static_cast<std::ptrdiff_t>(row) * src_stride;
        std::uint8_t* out = dst + static_cast<std::ptrdiff_t>(row) * dst_stride;
        for (int col = 0; col < width; ++col) out[col] = in[2 * col];
    }
}

}  // namespace kestrel::camera
