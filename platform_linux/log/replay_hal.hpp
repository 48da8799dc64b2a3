// The hal as a log remembers it: ReplayInputs hands out the recorded inputs tick by tick,
// ReplayDecisions compares what the replayed stack decides with the recorded decisions, and
// the Replay* classes implement the hal interfaces over them.
#pragma once

#include <vector>

#include "hal/autopilot_link.hpp"
#include "hal/clock.hpp"
#include "hal/depth_camera.hpp"
#include "hal/target_cameras.hpp"
#include "platform_linux/log/log_reader.hpp"
#include "platform_linux/log/replay.hpp"
#include "tracker/flight_stack.hpp"

namespace kestrel::flightlog {

class ReplayInputs {
  public:
    enum class Group { kTick, kExternalPrediction, kTrackerCommand, kPlannerFailure, kNone };
    ReplayInputs(LogReader& reader, const ReplayOptions& options)
        : reader_(reader), options_(options) {}

    // The next complete group of inputs: a tick (its clock reading and every hal read of it),
    // or one tracker input given outside hal (then in record()). kNone at the end, or when the
    // rest was cut off (tail_skipped()).
    Group next_group();
    const Record& record() const { return single_; }

    // The next input of the current tick; nullptr (and desync()) when it is not of `type`.
    const Record* take(RecordType type);
    bool tick_used_up() const { return group_pos_ == group_size_; }
    bool desynced() const { return desynced_; }
    const FieldDiff& desync() const { return desync_; }
    std::uint64_t desync_index() const { return desync_index_; }
    std::uint64_t desync_offset() const { return desync_offset_; }
    bool tail_skipped() const { return tail_skipped_; }
    void mark_desync(const char* field, const std::string& recorded, const std::string& replayed,
                     const Record* at);

  private:
    bool fetch(Record& out);  // the next input record; false at the end of the stream

    LogReader& reader_;
    const ReplayOptions& options_;
    std::vector<Record> group_;
    std::size_t group_size_ = 0;
    std::size_t group_pos_ = 0;
    Record pending_;
    bool have_pending_ = false;
    bool stream_done_ = false;
    Record single_;
    bool tail_skipped_ = false;
    bool desynced_ = false;
    FieldDiff desync_;
    std::uint64_t desync_index_ = 0;
    std::uint64_t desync_offset_ = 0;
};

class ReplayDecisions {
  public:
    // Decisions made after the inputs went out of step (`inputs`.desynced()) are not compared:
    // the input divergence is the first one.
    ReplayDecisions(LogReader& reader, const ReplayInputs& inputs, const ReplayOptions& options,
                    ReplayResult& result)
        : reader_(reader), inputs_(inputs), options_(options), result_(result) {}
    void on_cycle(const tracker::CycleStatus& replayed);
    Status on_setpoint(const hal::Setpoint& replayed);
    Status on_command(hal::AutopilotCommand command, double value);
    // Recorded decisions the replay never made count as a divergence, unless they belong to
    // the cut-off tail that was not replayed (`tail_skipped`).
    void finish(bool tail_skipped);

  private:
    // The next recorded decision into record_; false when there is none.
    bool fetch();
    bool expect(RecordType type, std::int64_t stamp_us);
    void diverge(const char* what, const FieldDiff& diff, std::int64_t stamp_us);

    LogReader& reader_;
    const ReplayInputs& inputs_;
    const ReplayOptions& options_;
    ReplayResult& result_;
    Record record_;
    bool exhausted_ = false;
};

class ReplayClock final : public hal::Clock {
  public:
    explicit ReplayClock(ReplayInputs& inputs) : inputs_(inputs) {}
    Timestamp now() const override;

  private:
    ReplayInputs& inputs_;
};

class ReplayAutopilotLink final : public hal::AutopilotLink {
  public:
    ReplayAutopilotLink(ReplayInputs& inputs, ReplayDecisions& decisions)
        : inputs_(inputs), decisions_(decisions) {}
    bool poll_state(hal::VehicleState& out) override;
    Status send_setpoint(const hal::Setpoint& setpoint) override {
        return decisions_.on_setpoint(setpoint);
    }
    Status command(hal::AutopilotCommand command, double value) override {
        return decisions_.on_command(command, value);
    }
    hal::LinkHealth health() const override;

  private:
    ReplayInputs& inputs_;
    ReplayDecisions& decisions_;
};

class ReplayTargetCameras final : public hal::TargetCameras {
  public:
    explicit ReplayTargetCameras(ReplayInputs& inputs) : inputs_(inputs) {}
    std::size_t poll(IVector<hal::TargetDetection>& out) override;
    Result<Eigen::Isometry3d> extrinsic(std::uint8_t camera_id) const override;

  private:
    ReplayInputs& inputs_;
};

class ReplayDepthCamera final : public hal::DepthCamera {
  public:
    explicit ReplayDepthCamera(ReplayInputs& inputs) : inputs_(inputs) {}
    bool poll(map::DepthFrame& out) override;
    Eigen::Isometry3d extrinsic() const override;

  private:
    ReplayInputs& inputs_;
    std::vector<std::uint16_t> pixels_;
};

class ReplayObserver final : public tracker::CycleObserver {
  public:
    explicit ReplayObserver(ReplayDecisions& decisions) : decisions_(decisions) {}
    void on_cycle(const tracker::CycleStatus& status) override { decisions_.on_cycle(status); }

  private:
    ReplayDecisions& decisions_;
};

}  // namespace kestrel::flightlog
