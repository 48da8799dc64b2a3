#include "link/mavlink_crc.hpp"

namespace kestrel::link {

std::uint16_t crc_accumulate(const std::uint8_t* data, std::size_t length, std::uint16_t crc) {
    for (std::size_t i = 0; i < length; ++i) crc = crc_accumulate(data[i], crc);
    return crc;
}

std::uint16_t crc_calculate(const std::uint8_t* data, std::size_t length) {
    return crc_accumulate(data, length, kCrcInit);
}

}  // namespace kestrel::link
