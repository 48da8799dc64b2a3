// CRC-32 (IEEE 802.3, reflected, polynomial 0xEDB88320), computed by zlib: the one checksum of
// the HIL socket protocol and the flight log. Pass the previous result as `crc` to continue a
// checksum over several pieces.
#pragma once

#include <cstddef>
#include <cstdint>

namespace kestrel::platform {

std::uint32_t crc32(const std::uint8_t* data, std::size_t length, std::uint32_t crc = 0);

}  // namespace kestrel::platform
