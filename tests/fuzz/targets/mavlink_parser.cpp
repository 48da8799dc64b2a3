// Bytes -> the MAVLink 2 parser, optionally behind a signature verifier; every delivered frame is
// decoded with its message decoder and re-encoded.
//
// Input layout: byte 0 = mode (bit 0 attach a verifier, bit 1 require signing, bit 2 the real
// SHA-256 instead of the all-zero one, bits 3..4 the verifier's clock: unknown, 2015, 2026 or far
// future), byte 1 = chunk size fed per parse() call (0: parse_byte, one byte at a time); the
// rest is the byte stream. With the all-zero "hash" a signature of six zero bytes is valid, so
// the fuzzer reaches the stream table, the replay and the window checks; the real hash covers
// the mbedTLS path (where practically every signature is bad).
#include "link/mavlink_parser.hpp"

#include <cstring>

#include "fuzz_targets.hpp"
#include "link/mavlink_frame.hpp"
#include "link/mavlink_messages.hpp"
#include "link/mavlink_signing.hpp"
#include "platform_linux/link/sha256_mbedtls.hpp"

namespace kestrel::fuzz {
namespace {

constexpr const char* kMavlinkTarget = "mavlink_parser";

class ZeroSha256 final : public link::Sha256 {
  public:
    void start() override {}
    void update(const std::uint8_t*, std::size_t) override {}
    void finish(Digest& digest) override { digest.fill(0); }
};

// Decodes `frame` as Message, encodes the result and checks it reproduces the known bytes.
template <typename Message>
void check_round_trip(const link::Frame& frame) {
    const Message message = frame.as<Message>();
    std::uint8_t encoded[link::kMaxPayloadLength] = {};
    message.encode(encoded);
    const std::size_t known = Message::info().max_length;
    KESTREL_FUZZ_CHECK(kMavlinkTarget, std::memcmp(encoded, frame.payload.data(), known) == 0);
}

void decode(const link::Frame& frame) {
    using namespace link;
    switch (frame.msgid) {
        case Heartbeat::kId:
            return check_round_trip<Heartbeat>(frame);
        case SystemTime::kId:
            return check_round_trip<SystemTime>(frame);
        case AttitudeQuaternion::kId:
            return check_round_trip<AttitudeQuaternion>(frame);
        case LocalPositionNed::kId:
            return check_round_trip<LocalPositionNed>(frame);
        case CommandLong::kId:
            return check_round_trip<CommandLong>(frame);
        case CommandAck::kId:
            return check_round_trip<CommandAck>(frame);
        case SetPositionTargetLocalNed::kId:
            return check_round_trip<SetPositionTargetLocalNed>(frame);
        case PositionTargetLocalNed::kId:
            return check_round_trip<PositionTargetLocalNed>(frame);
        case Timesync::kId:
            return check_round_trip<Timesync>(frame);
        case Statustext::kId:
            return check_round_trip<Statustext>(frame);
        case Odometry::kId:
            return check_round_trip<Odometry>(frame);
        default:
            fuzz_invariant_failed(kMavlinkTarget,
                                  "a frame of a message missing from the decoder switch");
    }
}

struct CheckingSink final : link::FrameSink {
    bool verifying = false;
    std::uint64_t frames = 0;

    void on_frame(const link::Frame& f) override {
        using namespace link;
        ++frames;
        KESTREL_FUZZ_CHECK(kMavlinkTarget, f.info != nullptr && f.info == find_message(f.msgid));
        KESTREL_FUZZ_CHECK(kMavlinkTarget, f.bytes != nullptr && f.bytes[0] == kMagicV2);
        const std::size_t signed_length = kHeaderLengthV2 + f.payload_length + kChecksumLength;
        KESTREL_FUZZ_CHECK(kMavlinkTarget,
                           f.length == signed_length + (f.is_signed ? kSignatureBlockLength : 0));
        KESTREL_FUZZ_CHECK(kMavlinkTarget, f.length <= kMaxFrameLength);
        KESTREL_FUZZ_CHECK(kMavlinkTarget,
                           f.is_signed == ((f.incompat_flags & kIncompatSigned) != 0));
        KESTREL_FUZZ_CHECK(kMavlinkTarget, (f.incompat_flags & ~kKnownIncompatFlags) == 0);
        const std::uint16_t crc =
            frame_checksum(f.bytes, kHeaderLengthV2, f.payload_length, f.info->crc_extra);
        KESTREL_FUZZ_CHECK(kMavlinkTarget,
                           f.bytes[kHeaderLengthV2 + f.payload_length] == (crc & 0xFF));
        KESTREL_FUZZ_CHECK(kMavlinkTarget,
                           f.bytes[kHeaderLengthV2 + f.payload_length + 1] == (crc >> 8));
        KESTREL_FUZZ_CHECK(kMavlinkTarget, std::memcmp(f.payload.data(), f.bytes + kHeaderLengthV2,
                                                       f.payload_length) == 0);
        for (std::size_t i = f.payload_length; i < f.payload.size(); ++i) {
            KESTREL_FUZZ_CHECK(kMavlinkTarget, f.payload[i] == 0);
        }
        if (verifying) {
            KESTREL_FUZZ_CHECK(kMavlinkTarget, is_accepted(f.signature));
        } else {
            KESTREL_FUZZ_CHECK(kMavlinkTarget, f.signature == SignatureCheck::kNotVerified);
        }
        decode(f);
    }
};

std::int64_t clock_for(unsigned selector) {
    switch (selector & 3U) {
        case 0:
            return 0;  // unknown: the newest accepted timestamp is the local time
        case 1:
            return link::kSigningEpochUnixUs + 1;
        case 2:
            return 1797033600LL * 1000000LL;  // 2026-12-12 00:00 UTC
        default:
            return INT64_MAX;  // clamps to the largest signing timestamp
    }
}

}  // namespace

int fuzz_mavlink_parser(const std::uint8_t* data, std::size_t size) {
    if (size < 2) return 0;
    const std::uint8_t mode = data[0];
    const std::size_t chunk = data[1];
    data += 2;
    size -= 2;

    static ZeroSha256 zero_sha;
    static platform::MbedtlsSha256 real_sha;  // allocates once, on first use
    link::SigningKey key;
    for (std::size_t i = 0; i < key.bytes.size(); ++i) key.bytes[i] = static_cast<std::uint8_t>(i);
    link::SignatureVerifierConfig config;
    config.require_signing = (mode & 2U) != 0;
    link::Sha256& sha = (mode & 4U) != 0 ? static_cast<link::Sha256&>(real_sha) : zero_sha;
    link::SignatureVerifier<4> verifier(sha, key, config);
    verifier.set_time_unix_us(clock_for(mode >> 3));

    link::FrameParser<4> parser;
    CheckingSink sink;
    if ((mode & 1U) != 0) {
        parser.set_verifier(&verifier);
        sink.verifying = true;
    }
    if (chunk == 0) {
        for (std::size_t i = 0; i < size; ++i) {
            parser.parse_byte(data[i], sink);
            KESTREL_FUZZ_CHECK(kMavlinkTarget, parser.bytes_held() < link::kMaxFrameLength);
        }
    } else {
        for (std::size_t at = 0; at < size; at += chunk) {
            const std::size_t n = size - at < chunk ? size - at : chunk;
            parser.parse(data + at, n, sink);
            KESTREL_FUZZ_CHECK(kMavlinkTarget, parser.bytes_held() < link::kMaxFrameLength);
        }
    }

    const link::ParserCounters& c = parser.counters();
    KESTREL_FUZZ_CHECK(kMavlinkTarget, c.frames_ok == sink.frames);
    KESTREL_FUZZ_CHECK(kMavlinkTarget, c.bytes_skipped <= size);
    // Every frame the verifier judged was either delivered or counted as rejected.
    if (sink.verifying) {
        KESTREL_FUZZ_CHECK(kMavlinkTarget,
                           verifier.results().total() == c.frames_ok + c.signature_rejected);
    } else {
        KESTREL_FUZZ_CHECK(kMavlinkTarget,
                           c.signature_rejected == 0 && verifier.results().total() == 0);
    }
    // Each tracked frame is new, repeated or follows a gap; the table caps how many are tracked.
    KESTREL_FUZZ_CHECK(kMavlinkTarget, c.untracked_senders <= c.frames_ok);

    // After a reset nothing half-received survives.
    parser.reset_frame();
    KESTREL_FUZZ_CHECK(kMavlinkTarget, parser.bytes_held() == 0);
    return 0;
}

}  // namespace kestrel::fuzz
