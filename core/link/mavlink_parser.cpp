#include "link/mavlink_parser.hpp"

#include <cstring>

#include "link/mavlink_wire.hpp"

namespace kestrel::link {

void BasicFrameParser::parse(const std::uint8_t* data, std::size_t length, FrameSink& sink) {
    for (std::size_t i = 0; i < length; ++i) parse_byte(data[i], sink);
}

void BasicFrameParser::reset_frame() {
    held_ = 0;
    scanned_ = 0;
    expected_ = 0;
    info_ = nullptr;
}

void BasicFrameParser::parse_byte(std::uint8_t byte, FrameSink& sink) {
    // Invariant: every held byte belongs to an incomplete candidate, so there is room.
    buffer_[held_++] = byte;
    while (scanned_ < held_) {
        ++scanned_;
        switch (examine()) {
            case Step::kNeedMore:
                break;
            case Step::kComplete:
                deliver(sink);
                consume_front(expected_);
                break;
            case Step::kNotStart:
                resynchronize();
                break;
            case Step::kBadIncompat:
                ++counters_.bad_incompat_flags;
                resynchronize();
                break;
            case Step::kUnknownId:
                ++counters_.unknown_message_ids;
                resynchronize();
                break;
            case Step::kBadCrc:
                ++counters_.crc_errors;
                resynchronize();
                break;
        }
    }
}

BasicFrameParser::Step BasicFrameParser::examine() {
    const std::uint8_t magic = buffer_[0];
    if (magic != kMagicV2 && magic != kMagicV1) return Step::kNotStart;
    const bool v2 = magic == kMagicV2;
    const std::size_t header = v2 ? kHeaderLengthV2 : kHeaderLengthV1;
    if (scanned_ < header) return Step::kNeedMore;
    if (scanned_ == header) {
        const std::size_t payload_length = buffer_[1];
        std::uint32_t msgid = buffer_[5];
        bool is_signed = false;
        if (v2) {
            if ((buffer_[2] & ~kKnownIncompatFlags) != 0) return Step::kBadIncompat;
            is_signed = (buffer_[2] & kIncompatSigned) != 0;
            msgid = static_cast<std::uint32_t>(buffer_[7] | (buffer_[8] << 8) | (buffer_[9] << 16));
        }
        info_ = find_message(msgid);
        if (info_ == nullptr) return Step::kUnknownId;
        expected_ =
            header + payload_length + kChecksumLength + (is_signed ? kSignatureBlockLength : 0);
        return Step::kNeedMore;
    }
    if (scanned_ < expected_) return Step::kNeedMore;
    const std::size_t payload_length = buffer_[1];
    const std::uint16_t received = wire::get_u16(buffer_.data() + header + payload_length);
    if (received != frame_checksum(buffer_.data(), header, payload_length, info_->crc_extra)) {
        return Step::kBadCrc;
    }
    return Step::kComplete;
}

// Drops the failed candidate's start byte and restarts at the next possible start among the
// bytes already held; they are examined again by parse_byte's loop.
void BasicFrameParser::resynchronize() {
    std::size_t next = 1;
    while (next < held_ && buffer_[next] != kMagicV2 && buffer_[next] != kMagicV1) ++next;
    if (buffer_[0] != kMagicV2 && buffer_[0] != kMagicV1) {
        counters_.bytes_skipped += next;
    } else {
        counters_.bytes_skipped += next - 1;
    }
    consume_front(next);
}

void BasicFrameParser::consume_front(std::size_t count) {
    if (count > held_) count = held_;
    held_ -= count;
    if (held_ > 0) std::memmove(buffer_.data(), buffer_.data() + count, held_);
    scanned_ = 0;
    expected_ = 0;
    info_ = nullptr;
}

void BasicFrameParser::deliver(FrameSink& sink) {
    if (buffer_[0] == kMagicV1) {
        ++counters_.mavlink1_frames;
        return;
    }
    Frame& f = frame_;
    f.payload_length = buffer_[1];
    f.incompat_flags = buffer_[2];
    f.compat_flags = buffer_[3];
    f.seq = buffer_[4];
    f.sysid = buffer_[5];
    f.compid = buffer_[6];
    f.msgid = info_->id;
    f.info = info_;
    f.payload.fill(0);
    std::memcpy(f.payload.data(), buffer_.data() + kHeaderLengthV2, f.payload_length);
    const std::size_t signed_length = kHeaderLengthV2 + f.payload_length + kChecksumLength;
    f.is_signed = (f.incompat_flags & kIncompatSigned) != 0;
    f.link_id = 0;
    f.signature_timestamp = 0;
    if (f.is_signed) {
        const std::uint8_t* block = buffer_.data() + signed_length;
        f.link_id = block[0];
        for (int i = 6; i >= 1; --i)
            f.signature_timestamp = (f.signature_timestamp << 8) | block[i];
    }
    f.signature = SignatureCheck::kNotVerified;
    if (verifier_ != nullptr) {
        f.signature =
            verifier_->verify(buffer_.data(), signed_length, f.is_signed, f.sysid, f.compid);
        if (!is_accepted(f.signature)) {
            ++counters_.signature_rejected;
            return;
        }
    }
    track_sequence(f.sysid, f.compid, f.seq);
    f.bytes = buffer_.data();
    f.length = expected_;
    ++counters_.frames_ok;
    sink.on_frame(f);
    f.bytes = nullptr;
}

void BasicFrameParser::track_sequence(std::uint8_t sysid, std::uint8_t compid, std::uint8_t seq) {
    SenderSequence* free_slot = nullptr;
    for (std::size_t i = 0; i < sender_capacity_; ++i) {
        SenderSequence& s = senders_[i];
        if (!s.used) {
            if (free_slot == nullptr) free_slot = &s;
            continue;
        }
        if (s.sysid != sysid || s.compid != compid) continue;
        const auto delta = static_cast<std::uint8_t>(seq - s.last_seq);
        if (delta == 0) {
            ++counters_.sequence_repeats;
        } else {
            counters_.sequence_lost += static_cast<std::uint64_t>(delta - 1);
        }
        s.last_seq = seq;
        return;
    }
    if (free_slot == nullptr) {
        ++counters_.untracked_senders;
        return;
    }
    free_slot->used = true;
    free_slot->sysid = sysid;
    free_slot->compid = compid;
    free_slot->last_seq = seq;
}

}  // namespace kestrel::link
