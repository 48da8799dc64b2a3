#include "link/mavlink_signing.hpp"

#include <cstring>

namespace kestrel::link {
namespace {

void put_u48(std::uint8_t* p, std::uint64_t v) {
    for (int i = 0; i < 6; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}

std::uint64_t get_u48(const std::uint8_t* p) {
    std::uint64_t v = 0;
    for (int i = 5; i >= 0; --i) v = (v << 8) | p[i];
    return v;
}

// Compares all bytes whatever the first difference, so timing does not leak the signature.
bool equal_signature(const std::uint8_t* a, const std::uint8_t* b) {
    std::uint8_t diff = 0;
    for (std::size_t i = 0; i < kSignatureLength; ++i)
        diff = static_cast<std::uint8_t>(diff | (a[i] ^ b[i]));
    return diff == 0;
}

}  // namespace

std::uint64_t signing_timestamp_from_unix_us(std::int64_t unix_us) {
    if (unix_us <= kSigningEpochUnixUs) return 0;
    const auto units = static_cast<std::uint64_t>((unix_us - kSigningEpochUnixUs) / 10);
    return units > kMaxSigningTimestamp ? kMaxSigningTimestamp : units;
}

std::array<std::uint8_t, kSignatureLength> compute_signature(Sha256& sha, const SigningKey& key,
                                                             const std::uint8_t* frame,
                                                             std::size_t signed_length,
                                                             std::uint8_t link_id,
                                                             std::uint64_t timestamp) {
    std::uint8_t tail[7];
    tail[0] = link_id;
    put_u48(tail + 1, timestamp);
    sha.start();
    sha.update(key.bytes.data(), key.bytes.size());
    sha.update(frame, signed_length);
    sha.update(tail, sizeof tail);
    Sha256::Digest digest{};
    sha.finish(digest);
    std::array<std::uint8_t, kSignatureLength> signature{};
    std::memcpy(signature.data(), digest.data(), kSignatureLength);
    return signature;
}

FrameSigner::FrameSigner(Sha256& sha, const SigningKey& key, std::uint8_t link_id)
    : sha_(sha), key_(key), link_id_(link_id) {}

void FrameSigner::set_time_unix_us(std::int64_t unix_us) {
    clock_timestamp_ = signing_timestamp_from_unix_us(unix_us);
}

std::uint64_t FrameSigner::sign(std::uint8_t* frame, std::size_t signed_length) {
    std::uint64_t timestamp = clock_timestamp_;
    if (timestamp <= last_timestamp_) timestamp = last_timestamp_ + 1;
    if (timestamp > kMaxSigningTimestamp) timestamp = kMaxSigningTimestamp;
    last_timestamp_ = timestamp;
    const auto signature = compute_signature(sha_, key_, frame, signed_length, link_id_, timestamp);
    std::uint8_t* block = frame + signed_length;
    block[0] = link_id_;
    put_u48(block + 1, timestamp);
    std::memcpy(block + 7, signature.data(), kSignatureLength);
    return timestamp;
}

const char* to_string(SignatureCheck check) {
    switch (check) {
        case SignatureCheck::kValid:
            return "valid";
        case SignatureCheck::kUnsignedAccepted:
            return "unsigned_accepted";
        case SignatureCheck::kUnsignedRejected:
            return "unsigned_rejected";
        case SignatureCheck::kBadSignature:
            return "bad_signature";
        case SignatureCheck::kReplayed:
            return "replayed";
        case SignatureCheck::kOutsideWindow:
            return "outside_window";
        case SignatureCheck::kStreamTableFull:
            return "stream_table_full";
        case SignatureCheck::kNotVerified:
            return "not_verified";
    }
    return "unknown";
}

BasicSignatureVerifier::BasicSignatureVerifier(Sha256& sha, const SigningKey& key,
                                               SignatureVerifierConfig config,
                                               SigningStream* streams, std::size_t capacity)
    : sha_(sha), key_(key), config_(config), streams_(streams), capacity_(capacity) {}

void BasicSignatureVerifier::set_time_unix_us(std::int64_t unix_us) {
    const std::uint64_t now = signing_timestamp_from_unix_us(unix_us);
    if (now > local_timestamp_) local_timestamp_ = now;
}

SignatureCheck BasicSignatureVerifier::verify(const std::uint8_t* frame, std::size_t signed_length,
                                              bool is_signed, std::uint8_t sysid,
                                              std::uint8_t compid) {
    const SignatureCheck result = check(frame, signed_length, is_signed, sysid, compid);
    results_.count(result);
    return result;
}

SignatureCheck BasicSignatureVerifier::check(const std::uint8_t* frame, std::size_t signed_length,
                                             bool is_signed, std::uint8_t sysid,
                                             std::uint8_t compid) {
    if (!is_signed) {
        return config_.require_signing ? SignatureCheck::kUnsignedRejected
                                       : SignatureCheck::kUnsignedAccepted;
    }
    const std::uint8_t* block = frame + signed_length;
    const std::uint8_t link_id = block[0];
    const std::uint64_t timestamp = get_u48(block + 1);
    const auto expected = compute_signature(sha_, key_, frame, signed_length, link_id, timestamp);
    if (!equal_signature(expected.data(), block + 7)) return SignatureCheck::kBadSignature;

    SigningStream* stream = nullptr;
    SigningStream* free_slot = nullptr;
    for (std::size_t i = 0; i < capacity_; ++i) {
        SigningStream& s = streams_[i];
        if (!s.used) {
            if (free_slot == nullptr) free_slot = &s;
        } else if (s.sysid == sysid && s.compid == compid && s.link_id == link_id) {
            stream = &s;
            break;
        }
    }
    if (stream != nullptr) {
        if (timestamp <= stream->last_timestamp) return SignatureCheck::kReplayed;
    } else {
        if (timestamp + config_.new_stream_window < local_timestamp_) {
            return SignatureCheck::kOutsideWindow;
        }
        if (free_slot == nullptr) return SignatureCheck::kStreamTableFull;
        stream = free_slot;
        stream->used = true;
        stream->sysid = sysid;
        stream->compid = compid;
        stream->link_id = link_id;
    }
    stream->last_timestamp = timestamp;
    if (timestamp > local_timestamp_) local_timestamp_ = timestamp;
    return SignatureCheck::kValid;
}

}  // namespace kestrel::link
