// Byte-at-a-time MAVLink 2 parser. It keeps the bytes of the frame it is assembling; whenever a
// candidate fails (bad incompat flags, unknown message id, CRC mismatch) it drops only the start
// byte and re-scans the bytes it already holds for the next 0xFD, so a false start in garbage
// never swallows a valid frame behind it. Work per input byte is bounded (one re-scan of at most
// 280 held bytes per failure); nothing allocates.
//
// Unknown message ids are rejected at the header: their CRC cannot be checked without CRC_EXTRA,
// so they are counted and re-scanned like garbage (a 0xFD inside such a payload may add to the
// count). MAVLink 1 frames (0xFE) are CRC-checked, counted and skipped: Kestrel speaks MAVLink 2
// only, and a counted v1 stream tells the operator the autopilot port is misconfigured.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "link/mavlink_frame.hpp"
#include "link/mavlink_signing.hpp"

namespace kestrel::link {

class FrameSink {
  public:
    virtual void on_frame(const Frame& frame) = 0;

  protected:
    ~FrameSink() = default;
};

// Adapts a lambda: `auto sink = make_frame_sink([&](const Frame& f) { ... });`
template <typename Callback>
class CallbackFrameSink final : public FrameSink {
  public:
    explicit CallbackFrameSink(Callback callback) : callback_(callback) {}
    void on_frame(const Frame& frame) override { callback_(frame); }

  private:
    Callback callback_;
};
template <typename Callback>
CallbackFrameSink<Callback> make_frame_sink(Callback callback) {
    return CallbackFrameSink<Callback>(callback);
}

struct ParserCounters {
    std::uint64_t frames_ok = 0;  // delivered to the sink
    std::uint64_t crc_errors = 0;
    std::uint64_t unknown_message_ids = 0;
    std::uint64_t bad_incompat_flags = 0;
    std::uint64_t signature_rejected = 0;  // CRC-valid but not accepted by the verifier
    std::uint64_t mavlink1_frames = 0;     // CRC-valid MAVLink 1 frames, skipped
    std::uint64_t sequence_lost = 0;       // frames missing by the per-sender sequence
    std::uint64_t sequence_repeats = 0;    // same seq twice in a row from a sender
    std::uint64_t untracked_senders = 0;   // frames from senders beyond the sequence table
    std::uint64_t bytes_skipped = 0;       // bytes dropped while looking for a frame start
};

struct SenderSequence {
    std::uint8_t sysid = 0;
    std::uint8_t compid = 0;
    std::uint8_t last_seq = 0;
    bool used = false;
};

// The parser without its sender table; use FrameParser<kMaxSenders>.
class BasicFrameParser {
  public:
    BasicFrameParser(const BasicFrameParser&) = delete;
    BasicFrameParser& operator=(const BasicFrameParser&) = delete;

    // With a verifier, every frame is checked (and, if it requires signing, unsigned ones are
    // rejected); without one, frames are delivered with signature == kNotVerified.
    void set_verifier(BasicSignatureVerifier* verifier) { verifier_ = verifier; }

    void parse_byte(std::uint8_t byte, FrameSink& sink);
    void parse(const std::uint8_t* data, std::size_t length, FrameSink& sink);
    // Forgets a half-received frame (e.g. after the UART was reopened).
    void reset_frame();

    const ParserCounters& counters() const { return counters_; }
    std::size_t bytes_held() const { return held_; }

  protected:
    BasicFrameParser(SenderSequence* senders, std::size_t capacity)
        : senders_(senders), sender_capacity_(capacity) {}
    ~BasicFrameParser() = default;

  private:
    enum class Step : std::uint8_t {
        kNeedMore,
        kComplete,
        kNotStart,
        kBadIncompat,
        kUnknownId,
        kBadCrc
    };

    Step examine();
    void resynchronize();
    void consume_front(std::size_t count);
    void deliver(FrameSink& sink);
    void track_sequence(std::uint8_t sysid, std::uint8_t compid, std::uint8_t seq);

    std::array<std::uint8_t, kMaxFrameLength> buffer_{};
    std::size_t held_ = 0;      // bytes in buffer_
    std::size_t scanned_ = 0;   // of those, examined as the current candidate
    std::size_t expected_ = 0;  // candidate frame length once its header is known
    const MessageInfo* info_ = nullptr;
    Frame frame_;
    BasicSignatureVerifier* verifier_ = nullptr;
    SenderSequence* senders_;
    std::size_t sender_capacity_;
    ParserCounters counters_;
};

namespace detail {
template <std::size_t kMaxSenders>
struct SenderSequenceStorage {
    std::array<SenderSequence, kMaxSenders> senders{};
};
}  // namespace detail

template <std::size_t kMaxSenders>
class FrameParser : private detail::SenderSequenceStorage<kMaxSenders>, public BasicFrameParser {
  public:
    FrameParser() : BasicFrameParser(this->senders.data(), kMaxSenders) {}
};

}  // namespace kestrel::link
