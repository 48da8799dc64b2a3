#include "link/mavlink_frame.hpp"

#include <cstring>

#include "link/mavlink_crc.hpp"
#include "link/mavlink_wire.hpp"

namespace kestrel::link {

std::uint16_t frame_checksum(const std::uint8_t* frame, std::size_t header_length,
                             std::size_t payload_length, std::uint8_t crc_extra) {
    const std::uint16_t crc =
        crc_accumulate(frame + 1, header_length - 1 + payload_length, kCrcInit);
    return crc_accumulate(crc_extra, crc);
}

std::size_t truncated_payload_length(const std::uint8_t* payload, std::size_t length) {
    while (length > 1 && payload[length - 1] == 0) --length;
    return length;
}

Result<std::size_t> FrameEncoder::encode_payload(std::uint32_t msgid, const std::uint8_t* payload,
                                                 std::size_t payload_length, std::uint8_t* out,
                                                 std::size_t capacity) {
    const MessageInfo* info = find_message(msgid);
    if (info == nullptr) return Status::kUnknownName;
    if (payload_length > kMaxPayloadLength || (payload_length > 0 && payload == nullptr)) {
        return Status::kInvalidArgument;
    }
    const std::size_t length =
        payload_length == 0 ? 0 : truncated_payload_length(payload, payload_length);
    const bool sign = signer_ != nullptr;
    const std::size_t total =
        kHeaderLengthV2 + length + kChecksumLength + (sign ? kSignatureBlockLength : 0);
    if (out == nullptr || capacity < total) return Status::kCapacityExceeded;

    out[0] = kMagicV2;
    out[1] = static_cast<std::uint8_t>(length);
    out[2] = sign ? kIncompatSigned : 0;
    out[3] = 0;
    out[4] = sequence_;
    out[5] = sysid_;
    out[6] = compid_;
    out[7] = static_cast<std::uint8_t>(msgid);
    out[8] = static_cast<std::uint8_t>(msgid >> 8);
    out[9] = static_cast<std::uint8_t>(msgid >> 16);
    if (length > 0) std::memcpy(out + kHeaderLengthV2, payload, length);
    wire::put_u16(out + kHeaderLengthV2 + length,
                  frame_checksum(out, kHeaderLengthV2, length, info->crc_extra));
    if (sign) signer_->sign(out, kHeaderLengthV2 + length + kChecksumLength);
    sequence_ = static_cast<std::uint8_t>(sequence_ + 1);
    return total;
}

}  // namespace kestrel::link
