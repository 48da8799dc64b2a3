// MAVLink 2 framing: the frame layout, the decoded Frame the parser hands out, and the encoder.
//
//   0 magic 0xFD | 1 len | 2 incompat | 3 compat | 4 seq | 5 sysid | 6 compid | 7..9 msgid (LE)
//   10.. payload (len bytes) | crc (2, LE) | signature block (13, only if incompat & 0x01)
//
// The encoder strips trailing zero bytes of the payload (keeping at least one byte) and
// counts the sequence; the CRC covers bytes 1..9+len and then the message's CRC_EXTRA.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "base/status.hpp"
#include "link/mavlink_messages.hpp"
#include "link/mavlink_signing.hpp"

namespace kestrel::link {

constexpr std::uint8_t kMagicV2 = 0xFD;
constexpr std::uint8_t kMagicV1 = 0xFE;
constexpr std::size_t kHeaderLengthV2 = 10;
constexpr std::size_t kHeaderLengthV1 = 6;
constexpr std::size_t kChecksumLength = 2;
constexpr std::uint8_t kIncompatSigned = 0x01;
constexpr std::uint8_t kKnownIncompatFlags = kIncompatSigned;
constexpr std::size_t kMaxFrameLength =
    kHeaderLengthV2 + kMaxPayloadLength + kChecksumLength + kSignatureBlockLength;  // 280

// The checksum of a frame whose header+payload are `frame[0, kHeaderLength + len)`.
std::uint16_t frame_checksum(const std::uint8_t* frame, std::size_t header_length,
                             std::size_t payload_length, std::uint8_t crc_extra);

// Payload length after stripping trailing zeros; never below 1 (MAVLink keeps the first byte).
std::size_t truncated_payload_length(const std::uint8_t* payload, std::size_t length);

// A CRC-checked MAVLink 2 frame of a known message, as delivered by the parser.
struct Frame {
    std::uint8_t payload_length = 0;  // on the wire (may be truncated, or longer than known)
    std::uint8_t incompat_flags = 0;
    std::uint8_t compat_flags = 0;
    std::uint8_t seq = 0;
    std::uint8_t sysid = 0;
    std::uint8_t compid = 0;
    std::uint32_t msgid = 0;
    const MessageInfo* info = nullptr;
    // Zero-filled past payload_length, so decode() always reads a full-length payload.
    std::array<std::uint8_t, kMaxPayloadLength> payload{};
    bool is_signed = false;
    std::uint8_t link_id = 0;               // when signed
    std::uint64_t signature_timestamp = 0;  // when signed
    SignatureCheck signature = SignatureCheck::kNotVerified;
    const std::uint8_t* bytes = nullptr;  // the raw frame, valid only inside on_frame()
    std::size_t length = 0;

    template <typename Message>
    bool is() const {
        return msgid == Message::kId;
    }
    // Decodes as `Message`; the caller has checked is<Message>().
    template <typename Message>
    Message as() const {
        return Message::decode(payload.data());
    }
};

class FrameEncoder {
  public:
    FrameEncoder(std::uint8_t sysid, std::uint8_t compid) : sysid_(sysid), compid_(compid) {}
    // nullptr (the default) sends unsigned frames. The signer must outlive the encoder.
    void set_signer(FrameSigner* signer) { signer_ = signer; }

    // Frames `payload[0, payload_length)` of message `msgid` into `out`. Returns the frame length;
    // kUnknownName for a message not in kMessageTable, kInvalidArgument for a payload longer than
    // 255 bytes, kCapacityExceeded when `capacity` is too small (nothing is sent then and the
    // sequence does not advance).
    Result<std::size_t> encode_payload(std::uint32_t msgid, const std::uint8_t* payload,
                                       std::size_t payload_length, std::uint8_t* out,
                                       std::size_t capacity);

    template <typename Message>
    Result<std::size_t> encode(const Message& message, std::uint8_t* out, std::size_t capacity) {
        std::uint8_t payload[kMaxPayloadLength];
        message.encode(payload);
        return encode_payload(Message::kId, payload, Message::info().max_length, out, capacity);
    }

    std::uint8_t next_sequence() const { return sequence_; }
    void set_next_sequence(std::uint8_t seq) { sequence_ = seq; }
    std::uint8_t sysid() const { return sysid_; }
    std::uint8_t compid() const { return compid_; }

  private:
    std::uint8_t sysid_;
    std::uint8_t compid_;
    std::uint8_t sequence_ = 0;
    FrameSigner* signer_ = nullptr;
};

}  // namespace kestrel::link
