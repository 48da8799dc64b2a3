// Little-endian field packing, byte by byte: independent of the host's byte order and alignment,
// so the same code is right on x86-64, aarch64 and armhf (where unaligned float loads can trap).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

namespace kestrel::link::wire {

inline void put_u8(std::uint8_t* p, std::uint8_t v) { p[0] = v; }
inline void put_u16(std::uint8_t* p, std::uint16_t v) {
    p[0] = static_cast<std::uint8_t>(v);
    p[1] = static_cast<std::uint8_t>(v >> 8);
}
inline void put_u32(std::uint8_t* p, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
inline void put_u64(std::uint8_t* p, std::uint64_t v) {
    for (int i = 0; i < 8; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
inline void put_i8(std::uint8_t* p, std::int8_t v) { p[0] = static_cast<std::uint8_t>(v); }
inline void put_i32(std::uint8_t* p, std::int32_t v) { put_u32(p, static_cast<std::uint32_t>(v)); }
inline void put_i64(std::uint8_t* p, std::int64_t v) { put_u64(p, static_cast<std::uint64_t>(v)); }
inline void put_f32(std::uint8_t* p, float v) {
    static_assert(sizeof(float) == 4, "IEEE-754 single precision expected");
    std::uint32_t bits = 0;
    std::memcpy(&bits, &v, sizeof bits);
    put_u32(p, bits);
}

inline std::uint8_t get_u8(const std::uint8_t* p) { return p[0]; }
inline std::uint16_t get_u16(const std::uint8_t* p) {
    return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}
inline std::uint32_t get_u32(const std::uint8_t* p) {
    std::uint32_t v = 0;
    for (int i = 3; i >= 0; --i) v = (v << 8) | p[i];
    return v;
}
inline std::uint64_t get_u64(const std::uint8_t* p) {
    std::uint64_t v = 0;
    for (int i = 7; i >= 0; --i) v = (v << 8) | p[i];
    return v;
}
inline std::int8_t get_i8(const std::uint8_t* p) { return static_cast<std::int8_t>(p[0]); }
inline std::int32_t get_i32(const std::uint8_t* p) { return static_cast<std::int32_t>(get_u32(p)); }
inline std::int64_t get_i64(const std::uint8_t* p) { return static_cast<std::int64_t>(get_u64(p)); }
inline float get_f32(const std::uint8_t* p) {
    const std::uint32_t bits = get_u32(p);
    float v = 0.0F;
    std::memcpy(&v, &bits, sizeof v);
    return v;
}

}  // namespace kestrel::link::wire
