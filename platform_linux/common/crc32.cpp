#include "platform_linux/common/crc32.hpp"

#include <zlib.h>

namespace kestrel::platform {

std::uint32_t crc32(const std::uint8_t* data, std::size_t length, std::uint32_t crc) {
    return static_cast<std::uint32_t>(::crc32_z(crc, data, length));
}

}  // namespace kestrel::platform
