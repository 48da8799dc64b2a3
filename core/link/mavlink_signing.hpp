// MAVLink 2 message signing. A signed frame carries 13 more bytes after its CRC: link id (1),
// timestamp (6, little-endian, 10 µs units since 2015-01-01 00:00 UTC) and the first 6 bytes of
// SHA-256(secret key ‖ header (10 bytes, from 0xFD) ‖ payload ‖ crc ‖ link id ‖ timestamp).
//
// Timestamp rules (MAVLink signing specification), per stream = (sysid, compid, link id):
//   - a known stream must send strictly increasing timestamps: anything else is a replay;
//   - a stream not seen before is accepted only if its timestamp is at most `new_stream_window`
//     (default 1 minute) behind the local timestamp, which is max(local clock, newest timestamp
//     accepted from anyone) — so a recorded frame cannot open a new stream long after the fact.
// Core reads no clock: the platform feeds set_time_unix_us() from the wall clock (0 when unknown;
// then the newest accepted timestamp alone is the local time).
// SHA-256 comes from the platform (mbedTLS) through link::Sha256.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "base/reject_counter.hpp"

namespace kestrel::link {

constexpr std::size_t kSignatureBlockLength = 13;  // link id + timestamp + signature
constexpr std::size_t kSignatureLength = 6;
constexpr std::int64_t kSigningEpochUnixUs = 1420070400LL * 1000000LL;  // 2015-01-01 UTC
constexpr std::uint64_t kMaxSigningTimestamp = (std::uint64_t{1} << 48) - 1;
constexpr std::uint64_t kDefaultNewStreamWindow = 6000000;  // 60 s in 10 µs units

// A small pure interface so core needs no crypto library.
class Sha256 {
  public:
    using Digest = std::array<std::uint8_t, 32>;
    virtual ~Sha256() = default;
    virtual void start() = 0;
    virtual void update(const std::uint8_t* data, std::size_t length) = 0;
    virtual void finish(Digest& digest) = 0;
};

struct SigningKey {
    std::array<std::uint8_t, 32> bytes{};
};

// Unix time in µs -> signing timestamp (10 µs units since 2015), clamped to [0, 2^48).
std::uint64_t signing_timestamp_from_unix_us(std::int64_t unix_us);

// The 6 signature bytes for `frame[0, signed_length)` (header ‖ payload ‖ crc).
std::array<std::uint8_t, kSignatureLength> compute_signature(Sha256& sha, const SigningKey& key,
                                                             const std::uint8_t* frame,
                                                             std::size_t signed_length,
                                                             std::uint8_t link_id,
                                                             std::uint64_t timestamp);

// Signs outgoing frames; timestamps are max(clock, previous + 1), so never repeat.
class FrameSigner {
  public:
    FrameSigner(Sha256& sha, const SigningKey& key, std::uint8_t link_id);
    void set_time_unix_us(std::int64_t unix_us);
    // Writes the 13-byte block at frame + signed_length (the caller has room and has set the
    // signed incompat flag before computing the CRC). Returns the timestamp used.
    std::uint64_t sign(std::uint8_t* frame, std::size_t signed_length);
    std::uint8_t link_id() const { return link_id_; }
    std::uint64_t last_timestamp() const { return last_timestamp_; }

  private:
    Sha256& sha_;
    SigningKey key_;
    std::uint8_t link_id_;
    std::uint64_t clock_timestamp_ = 0;
    std::uint64_t last_timestamp_ = 0;
};

enum class SignatureCheck : std::uint8_t {
    kValid = 0,
    kUnsignedAccepted,  // unsigned frame while signing is not required
    kUnsignedRejected,  // unsigned frame while signing is required
    kBadSignature,
    kReplayed,         // timestamp not after the stream's previous one
    kOutsideWindow,    // new stream whose timestamp is too far behind local time
    kStreamTableFull,  // valid, but no room to remember the stream: rejected (cannot stop replays)
    kCount,
    kNotVerified = kCount,  // no verifier attached to the parser: not a verdict, never counted
};
const char* to_string(SignatureCheck check);
constexpr bool is_accepted(SignatureCheck c) {
    return c == SignatureCheck::kValid || c == SignatureCheck::kUnsignedAccepted;
}

struct SigningStream {
    std::uint8_t sysid = 0;
    std::uint8_t compid = 0;
    std::uint8_t link_id = 0;
    bool used = false;
    std::uint64_t last_timestamp = 0;
};

struct SignatureVerifierConfig {
    bool require_signing = true;
    std::uint64_t new_stream_window = kDefaultNewStreamWindow;  // 10 µs units
};

// Verification without storage; use SignatureVerifier<kMaxStreams>.
class BasicSignatureVerifier {
  public:
    BasicSignatureVerifier(const BasicSignatureVerifier&) = delete;
    BasicSignatureVerifier& operator=(const BasicSignatureVerifier&) = delete;

    void set_time_unix_us(std::int64_t unix_us);
    // `frame[0, signed_length)` is header ‖ payload ‖ crc of a CRC-valid frame; when
    // `is_signed`, the 13-byte block follows it. Updates the stream table when accepted.
    SignatureCheck verify(const std::uint8_t* frame, std::size_t signed_length, bool is_signed,
                          std::uint8_t sysid, std::uint8_t compid);

    const SignatureVerifierConfig& config() const { return config_; }
    const RejectCounter<SignatureCheck>& results() const { return results_; }
    std::uint64_t local_timestamp() const { return local_timestamp_; }

  protected:
    BasicSignatureVerifier(Sha256& sha, const SigningKey& key, SignatureVerifierConfig config,
                           SigningStream* streams, std::size_t capacity);
    ~BasicSignatureVerifier() = default;

  private:
    SignatureCheck check(const std::uint8_t* frame, std::size_t signed_length, bool is_signed,
                         std::uint8_t sysid, std::uint8_t compid);

    Sha256& sha_;
    SigningKey key_;
    SignatureVerifierConfig config_;
    SigningStream* streams_;
    std::size_t capacity_;
    std::uint64_t local_timestamp_ = 0;
    RejectCounter<SignatureCheck> results_;  // every verdict, accepted ones included
};

namespace detail {
// A base listed first, so the table exists before BasicSignatureVerifier stores its address.
template <std::size_t kMaxStreams>
struct SigningStreamStorage {
    std::array<SigningStream, kMaxStreams> streams{};
};
}  // namespace detail

template <std::size_t kMaxStreams>
class SignatureVerifier : private detail::SigningStreamStorage<kMaxStreams>,
                          public BasicSignatureVerifier {
  public:
    SignatureVerifier(Sha256& sha, const SigningKey& key, SignatureVerifierConfig config = {})
        : BasicSignatureVerifier(sha, key, config, this->streams.data(), kMaxStreams) {}
};

}  // namespace kestrel::link
