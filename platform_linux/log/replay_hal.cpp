#include "platform_linux/log/replay_hal.hpp"

#include <cstring>
#include <utility>

#include "platform_linux/log/decision_diff.hpp"
#include "platform_linux/log/depth_coding.hpp"

namespace kestrel::flightlog {

namespace {

bool tick_input(RecordType t) {
    return is_input(t) && t != RecordType::kExternalPrediction &&
           t != RecordType::kTrackerCommand && t != RecordType::kPlannerFailure &&
           t != RecordType::kClock;
}

}  // namespace

// --- inputs --------------------------------------------------------------------------------

bool ReplayInputs::fetch(Record& out) {
    while (!stream_done_) {
        const ReadStatus s = reader_.next(out);
        if (s != ReadStatus::kOk) {
            stream_done_ = true;
            return false;
        }
        if (out.type == RecordType::kBudgetReached) {
            stream_done_ = true;
            return false;
        }
        if (is_input(out.type)) return true;
        if (!is_decision(out.type) && options_.on_side_record) options_.on_side_record(out);
    }
    return false;
}

ReplayInputs::Group ReplayInputs::next_group() {
    group_size_ = group_pos_ = 0;
    if (desynced_) return Group::kNone;
    if (!have_pending_) {
        if (!fetch(pending_)) return Group::kNone;
        have_pending_ = true;
    }
    if (pending_.type == RecordType::kExternalPrediction ||
        pending_.type == RecordType::kTrackerCommand ||
        pending_.type == RecordType::kPlannerFailure) {
        std::swap(single_, pending_);
        have_pending_ = false;
        if (single_.type == RecordType::kExternalPrediction) return Group::kExternalPrediction;
        if (single_.type == RecordType::kTrackerCommand) return Group::kTrackerCommand;
        return Group::kPlannerFailure;
    }
    if (pending_.type != RecordType::kClock) {
        mark_desync("input sequence", "clock (a tick's start)", to_string(pending_.type),
                    &pending_);
        return Group::kNone;
    }
    if (group_.empty()) group_.resize(8);
    std::swap(group_[0], pending_);
    have_pending_ = false;
    group_size_ = 1;
    while (true) {
        if (group_size_ == group_.size()) group_.resize(group_.size() * 2);
        Record& r = group_[group_size_];
        if (!fetch(r)) {
            // A tick is complete only if the recorder closed the log after it.
            if (reader_.status() == ReadStatus::kEnd && !reader_.budget_reached())
                return Group::kTick;
            tail_skipped_ = true;
            group_size_ = 0;
            return Group::kNone;
        }
        if (!tick_input(r.type)) {
            std::swap(pending_, r);
            have_pending_ = true;
            return Group::kTick;
        }
        ++group_size_;
    }
}

void ReplayInputs::mark_desync(const char* field, const std::string& recorded,
                               const std::string& replayed, const Record* at) {
    if (desynced_) return;
    desynced_ = true;
    desync_.field = field;
    desync_.recorded = recorded;
    desync_.replayed = replayed;
    desync_index_ = at != nullptr ? at->index : 0;
    desync_offset_ = at != nullptr ? at->offset : 0;
}

const Record* ReplayInputs::take(RecordType type) {
    if (desynced_) return nullptr;
    if (group_pos_ >= group_size_) {
        mark_desync("input sequence", "end of the tick's inputs",
                    std::string("a read of ") + to_string(type), nullptr);
        return nullptr;
    }
    const Record& r = group_[group_pos_];
    if (r.type != type) {
        mark_desync("input sequence", to_string(r.type),
                    std::string("a read of ") + to_string(type), &r);
        return nullptr;
    }
    ++group_pos_;
    return &r;
}

Timestamp ReplayClock::now() const {
    const Record* r = inputs_.take(RecordType::kClock);
    if (r == nullptr) return Timestamp();
    ByteReader br = r->reader();
    return br.time();
}

bool ReplayAutopilotLink::poll_state(hal::VehicleState& out) {
    const Record* r = inputs_.take(RecordType::kVehicleState);
    if (r == nullptr) return false;
    ByteReader br = r->reader();
    bool has = false;
    hal::VehicleState s;
    if (!decode_vehicle_state(br, has, s)) {
        inputs_.mark_desync("vehicle_state payload", "decodable", "malformed", r);
        return false;
    }
    if (has) out = s;
    return has;
}

hal::LinkHealth ReplayAutopilotLink::health() const {
    hal::LinkHealth h;
    const Record* r = inputs_.take(RecordType::kLinkHealth);
    if (r == nullptr) return h;
    ByteReader br = r->reader();
    if (!decode_link_health(br, h))
        inputs_.mark_desync("link_health payload", "decodable", "malformed", r);
    return h;
}

std::size_t ReplayTargetCameras::poll(IVector<hal::TargetDetection>& out) {
    const Record* r = inputs_.take(RecordType::kDetections);
    if (r == nullptr) return 0;
    ByteReader br = r->reader();
    const std::uint32_t n = br.u32();
    std::size_t added = 0;
    for (std::uint32_t i = 0; i < n && !br.failed(); ++i) {
        const hal::TargetDetection d = decode_detection(br);
        if (br.failed() || !out.push_back(d)) break;
        ++added;
    }
    if (added != n) inputs_.mark_desync("detections", std::to_string(n), std::to_string(added), r);
    return added;
}

Result<Eigen::Isometry3d> ReplayTargetCameras::extrinsic(std::uint8_t camera_id) const {
    const Record* r = inputs_.take(RecordType::kCameraExtrinsic);
    if (r == nullptr) return Status::kNotFound;
    ByteReader br = r->reader();
    const std::uint8_t recorded_id = br.u8();
    const auto status = static_cast<Status>(br.u8());
    if (recorded_id != camera_id) {
        inputs_.mark_desync("camera_extrinsic.camera_id", std::to_string(recorded_id),
                            std::to_string(camera_id), r);
        return Status::kNotFound;
    }
    if (status != Status::kOk) return status;
    const Eigen::Isometry3d e = br.iso();
    if (br.failed()) {
        inputs_.mark_desync("camera_extrinsic payload", "decodable", "malformed", r);
        return Status::kNotFound;
    }
    return e;
}

bool ReplayDepthCamera::poll(map::DepthFrame& out) {
    const Record* r = inputs_.take(RecordType::kDepthFrame);
    if (r == nullptr) return false;
    ByteReader br = r->reader();
    bool has = false;
    map::DepthFrame f;
    if (!decode_depth_frame(br, has, f, pixels_)) {
        inputs_.mark_desync("depth_frame payload", "decodable", "malformed", r);
        return false;
    }
    if (has) out = f;
    return has;
}

Eigen::Isometry3d ReplayDepthCamera::extrinsic() const {
    const Record* r = inputs_.take(RecordType::kDepthExtrinsic);
    if (r == nullptr) return Eigen::Isometry3d::Identity();
    ByteReader br = r->reader();
    return br.iso();
}

// --- decisions -----------------------------------------------------------------------------

bool ReplayDecisions::fetch() {
    while (!exhausted_) {
        if (reader_.next(record_) != ReadStatus::kOk ||
            record_.type == RecordType::kBudgetReached) {
            exhausted_ = true;
            return false;
        }
        if (is_decision(record_.type)) return true;
    }
    return false;
}

void ReplayDecisions::diverge(const char* what, const FieldDiff& diff, std::int64_t stamp_us) {
    ++result_.mismatches;
    if (result_.diverged) return;
    result_.diverged = true;
    result_.first.record_index = record_.index;
    result_.first.offset = record_.offset;
    result_.first.stamp_us = stamp_us;
    result_.first.what = what;
    result_.first.diff = diff;
}

// True when a recorded decision of `type` is there to compare with.
bool ReplayDecisions::expect(RecordType type, std::int64_t stamp_us) {
    if (inputs_.desynced()) return false;
    if (!fetch()) {
        // An intact log ends after its last decision: one more is a divergence. A cut-off log
        // simply does not have it.
        if (reader_.status() == ReadStatus::kEnd && !reader_.budget_reached()) {
            record_.index = reader_.records();
            record_.offset = 0;
            diverge(to_string(type), FieldDiff{"record", "(end of log)", to_string(type)},
                    stamp_us);
        } else {
            ++result_.not_compared;
        }
        return false;
    }
    if (record_.type != type) {
        diverge(to_string(type), FieldDiff{"record type", to_string(record_.type), to_string(type)},
                stamp_us);
        return false;
    }
    return true;
}

void ReplayDecisions::on_cycle(const tracker::CycleStatus& replayed) {
    bool matched = false;
    if (expect(RecordType::kCycle, replayed.stamp.us())) {
        ++result_.cycles_compared;
        ByteReader br = record_.reader();
        tracker::CycleStatus recorded;
        FieldDiff diff;
        if (!decode_cycle(br, recorded))
            diverge("cycle", FieldDiff{"payload", "malformed", "-"}, replayed.stamp.us());
        else if (diff_cycle(recorded, replayed, diff))
            diverge("cycle", diff, replayed.stamp.us());
        else
            matched = true;
    }
    if (options_.on_cycle) options_.on_cycle(replayed, matched);
}

Status ReplayDecisions::on_setpoint(const hal::Setpoint& replayed) {
    bool matched = false;
    Status returned = Status::kOk;
    if (expect(RecordType::kSetpoint, replayed.stamp.us())) {
        ++result_.setpoints_compared;
        ByteReader br = record_.reader();
        hal::Setpoint recorded;
        FieldDiff diff;
        if (!decode_setpoint(br, recorded, returned))
            diverge("setpoint", FieldDiff{"payload", "malformed", "-"}, replayed.stamp.us());
        else if (diff_setpoint(recorded, replayed, diff))
            diverge("setpoint", diff, replayed.stamp.us());
        else
            matched = true;
    }
    if (options_.on_setpoint) options_.on_setpoint(replayed, returned, matched);
    return returned;
}

Status ReplayDecisions::on_command(hal::AutopilotCommand command, double value) {
    bool matched = false;
    Status returned = Status::kOk;
    if (expect(RecordType::kAutopilotCommand, 0)) {
        ++result_.commands_compared;
        ByteReader br = record_.reader();
        const auto recorded = static_cast<hal::AutopilotCommand>(br.u8());
        const double recorded_value = br.f64();
        returned = static_cast<Status>(br.u8());
        FieldDiff diff;
        if (br.failed()) {
            diverge("autopilot_command", FieldDiff{"payload", "malformed", "-"}, 0);
        } else if (recorded != command) {
            diverge("autopilot_command",
                    FieldDiff{"command", std::to_string(static_cast<int>(recorded)),
                              std::to_string(static_cast<int>(command))},
                    0);
        } else if (std::memcmp(&recorded_value, &value, sizeof value) != 0) {
            diverge("autopilot_command",
                    FieldDiff{"value", std::to_string(recorded_value), std::to_string(value)}, 0);
        } else {
            matched = true;
        }
    }
    if (options_.on_command) options_.on_command(command, value, matched);
    return returned;
}

void ReplayDecisions::finish(bool tail_skipped) {
    if (tail_skipped) {
        while (fetch()) ++result_.not_compared;
        return;
    }
    if (fetch()) {
        diverge(to_string(record_.type),
                FieldDiff{"record", to_string(record_.type), "(no such decision in the replay)"},
                0);
        while (fetch()) ++result_.mismatches;
    }
}

}  // namespace kestrel::flightlog
