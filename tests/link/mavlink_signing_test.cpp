// Signing: the mbedTLS SHA-256, signed frames accepted, tampering / wrong key / replay / old
// streams rejected, and "signing required" rejecting unsigned frames.
#include "link/mavlink_signing.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <initializer_list>
#include <vector>

#include "link/mavlink_frame.hpp"
#include "link/mavlink_parser.hpp"
#include "link_test_support.hpp"
#include "platform_linux/link/sha256_mbedtls.hpp"

namespace kestrel::link {
namespace {

using Bytes = std::vector<std::uint8_t>;
constexpr std::int64_t kUnix2024Us = 1704067200LL * 1000000LL;

SigningKey test_key(std::uint8_t seed) {
    SigningKey key;
    for (std::size_t i = 0; i < key.bytes.size(); ++i)
        key.bytes[i] = static_cast<std::uint8_t>(seed + 7 * i);
    return key;
}

TEST(MavlinkSigning, MbedtlsSha256KnownAnswer) {
    platform::MbedtlsSha256 sha;
    sha.start();
    sha.update(reinterpret_cast<const std::uint8_t*>("abc"), 3);
    Sha256::Digest d{};
    sha.finish(d);
    const std::uint8_t expected[4] = {0xBA, 0x78, 0x16, 0xBF};  // SHA-256("abc") starts ba7816bf
    EXPECT_EQ(0, std::memcmp(d.data(), expected, 4));
    EXPECT_EQ(d[31], 0xAD);
}

TEST(MavlinkSigning, TimestampUnitsAndEpoch) {
    EXPECT_EQ(signing_timestamp_from_unix_us(kSigningEpochUnixUs), 0U);
    EXPECT_EQ(signing_timestamp_from_unix_us(kSigningEpochUnixUs + 1000000), 100000U);
    EXPECT_EQ(signing_timestamp_from_unix_us(0), 0U);
}

class SigningFixture : public ::testing::Test {
  protected:
    Bytes signed_heartbeat(FrameSigner& signer, std::uint8_t seq) {
        FrameEncoder encoder(1, 1);
        encoder.set_next_sequence(seq);
        encoder.set_signer(&signer);
        std::uint8_t out[kMaxFrameLength];
        const Result<std::size_t> n = encoder.encode(test::sample_heartbeat(), out, sizeof out);
        return n.ok() ? Bytes(out, out + n.value()) : Bytes();
    }
    platform::MbedtlsSha256 sha_;
};

TEST_F(SigningFixture, SignedFramesAcceptedTamperedAndReplayedRejected) {
    FrameSigner signer(sha_, test_key(1), 3);
    signer.set_time_unix_us(kUnix2024Us);
    const Bytes first = signed_heartbeat(signer, 0);
    const Bytes second = signed_heartbeat(signer, 1);
    ASSERT_EQ(first.size(), 10U + 9U + 2U + 13U);
    EXPECT_EQ(first[2], kIncompatSigned);
    EXPECT_EQ(first[21], 3);  // link id
    EXPECT_EQ(signer.last_timestamp(), signing_timestamp_from_unix_us(kUnix2024Us) + 1);

    SignatureVerifier<4> verifier(sha_, test_key(1));
    verifier.set_time_unix_us(kUnix2024Us);
    FrameParser<4> parser;
    parser.set_verifier(&verifier);
    test::Collector sink;
    Bytes tampered = second;
    tampered[12] ^= 0x40;  // payload byte changed: CRC recomputed below, signature now wrong
    const std::uint16_t crc =
        frame_checksum(tampered.data(), kHeaderLengthV2, tampered[1], Heartbeat::info().crc_extra);
    tampered[19] = static_cast<std::uint8_t>(crc);
    tampered[20] = static_cast<std::uint8_t>(crc >> 8);
    for (const Bytes* b :
         std::initializer_list<const Bytes*>{&first, &tampered, &second, &first, &second}) {
        parser.parse(b->data(), b->size(), sink);
    }
    ASSERT_EQ(sink.frames.size(), 2U);
    EXPECT_TRUE(sink.frames[0].frame.is_signed);
    EXPECT_EQ(sink.frames[0].frame.signature, SignatureCheck::kValid);
    EXPECT_EQ(sink.frames[0].frame.link_id, 3);
    EXPECT_EQ(verifier.results().get(SignatureCheck::kValid), 2U);
    EXPECT_EQ(verifier.results().get(SignatureCheck::kBadSignature), 1U);
    EXPECT_EQ(verifier.results().get(SignatureCheck::kReplayed), 2U);
    EXPECT_EQ(parser.counters().signature_rejected, 3U);
    EXPECT_EQ(parser.counters().crc_errors, 0U);
}

TEST_F(SigningFixture, WrongKeyAndUnsignedRejectedWhenRequired) {
    FrameSigner other(sha_, test_key(2), 0);
    other.set_time_unix_us(kUnix2024Us);
    const Bytes wrong_key = signed_heartbeat(other, 0);
    const Bytes unsigned_frame = test::frame_bytes(test::sample_heartbeat(), 1);
    SignatureVerifier<4> required(sha_, test_key(1));
    FrameParser<4> parser;
    parser.set_verifier(&required);
    test::CountingSink sink;
    parser.parse(wrong_key.data(), wrong_key.size(), sink);
    parser.parse(unsigned_frame.data(), unsigned_frame.size(), sink);
    EXPECT_EQ(sink.count, 0U);
    EXPECT_EQ(required.results().get(SignatureCheck::kBadSignature), 1U);
    EXPECT_EQ(required.results().get(SignatureCheck::kUnsignedRejected), 1U);

    SignatureVerifierConfig optional;
    optional.require_signing = false;
    SignatureVerifier<4> lenient(sha_, test_key(1), optional);
    FrameParser<4> parser2;
    parser2.set_verifier(&lenient);
    test::Collector collected;
    parser2.parse(unsigned_frame.data(), unsigned_frame.size(), collected);
    parser2.parse(wrong_key.data(), wrong_key.size(), collected);  // badly signed: still rejected
    ASSERT_EQ(collected.frames.size(), 1U);
    EXPECT_EQ(collected.frames[0].frame.signature, SignatureCheck::kUnsignedAccepted);
}

TEST_F(SigningFixture, NewStreamOnlyWithinWindowOfLocalTime) {
    FrameSigner old_sender(sha_, test_key(1), 0);
    old_sender.set_time_unix_us(kUnix2024Us - 61LL * 1000000LL);  // 61 s behind
    const Bytes old_frame = signed_heartbeat(old_sender, 0);
    FrameSigner recent(sha_, test_key(1), 1);
    recent.set_time_unix_us(kUnix2024Us - 59LL * 1000000LL);
    const Bytes recent_frame = signed_heartbeat(recent, 0);
    SignatureVerifier<4> verifier(sha_, test_key(1));
    verifier.set_time_unix_us(kUnix2024Us);
    FrameParser<4> parser;
    parser.set_verifier(&verifier);
    test::CountingSink sink;
    parser.parse(old_frame.data(), old_frame.size(), sink);
    parser.parse(recent_frame.data(), recent_frame.size(), sink);
    EXPECT_EQ(sink.count, 1U);
    EXPECT_EQ(verifier.results().get(SignatureCheck::kOutsideWindow), 1U);
}

TEST_F(SigningFixture, StreamTableFullIsRejectedAndCounted) {
    SignatureVerifier<1> verifier(sha_, test_key(1));
    FrameParser<4> parser;
    parser.set_verifier(&verifier);
    test::CountingSink sink;
    for (std::uint8_t link = 0; link < 2; ++link) {
        FrameSigner signer(sha_, test_key(1), link);
        signer.set_time_unix_us(kUnix2024Us);
        const Bytes f = signed_heartbeat(signer, 0);
        parser.parse(f.data(), f.size(), sink);
    }
    EXPECT_EQ(sink.count, 1U);
    EXPECT_EQ(verifier.results().get(SignatureCheck::kStreamTableFull), 1U);
}

TEST_F(SigningFixture, SignerTimestampsStrictlyIncreaseWithAStoppedClock) {
    FrameSigner signer(sha_, test_key(1), 0);
    signer.set_time_unix_us(kUnix2024Us);
    std::uint64_t last = 0;
    for (int i = 0; i < 5; ++i) {
        signed_heartbeat(signer, 0);
        EXPECT_GT(signer.last_timestamp(), last);
        last = signer.last_timestamp();
    }
}

}  // namespace
}  // namespace kestrel::link
