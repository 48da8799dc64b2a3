// CRC-16/MCRF4XX (the "X.25" checksum of MAVLink): polynomial 0x1021 reflected, initial value
// 0xFFFF, no final xor. Accumulate byte by byte so the frame parser and encoder can feed the
// header, the payload and the message's CRC_EXTRA without copying them together.
#pragma once

#include <cstddef>
#include <cstdint>

namespace kestrel::link {

constexpr std::uint16_t kCrcInit = 0xFFFF;

constexpr std::uint16_t crc_accumulate(std::uint8_t byte, std::uint16_t crc) {
    std::uint8_t tmp = static_cast<std::uint8_t>(byte ^ static_cast<std::uint8_t>(crc & 0xFF));
    tmp = static_cast<std::uint8_t>(tmp ^ static_cast<std::uint8_t>(tmp << 4));
    return static_cast<std::uint16_t>((crc >> 8) ^ (tmp << 8) ^ (tmp << 3) ^ (tmp >> 4));
}

std::uint16_t crc_accumulate(const std::uint8_t* data, std::size_t length, std::uint16_t crc);

// CRC of a whole buffer, starting from kCrcInit.
std::uint16_t crc_calculate(const std::uint8_t* data, std::size_t length);

}  // namespace kestrel::link
