// Depth frames in the flight log: only the pixels the mapper reads, zero runs and small
// differences packed (docs/flight_log.md).
#pragma once

#include <cstdint>
#include <vector>

#include "map/map_frames.hpp"
#include "platform_linux/log/log_format.hpp"

namespace kestrel::flightlog {

// Depth frame: the frame's fields, then the pixels at (skip*i, skip*j) in row-major order as
// runs [zeros u16][literals u16][codes]: a literal is its difference to the previous non-zero
// pixel as a signed byte, or 0x80 then the u16 value. `has` false encodes "no frame".
void encode_depth_frame(ByteWriter& w, bool has, const map::DepthFrame& f, int pixel_skip);
// Fills `f` with a contiguous image in `pixels` (unread pixels zero); false when malformed.
bool decode_depth_frame(ByteReader& r, bool& has, map::DepthFrame& f,
                        std::vector<std::uint16_t>& pixels);

}  // namespace kestrel::flightlog
