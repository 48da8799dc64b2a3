// Recording at the hal boundary: decorators around the real clock, autopilot link, target
// cameras and depth camera that pass every call through and write what the flight stack read
// (inputs) and what it sent (decisions) to a LogWriter; a CycleObserver for the planning
// cycles; and FlightRecorder, which bundles them for a binary (kestrel_sim, kestrel_flight).
#pragma once

#include <memory>
#include <string>

#include "hal/autopilot_link.hpp"
#include "hal/clock.hpp"
#include "hal/depth_camera.hpp"
#include "hal/target_cameras.hpp"
#include "platform_linux/log/log_writer.hpp"
#include "tracker/flight_stack.hpp"

namespace kestrel::flightlog {

class RecordingClock final : public hal::Clock {
  public:
    RecordingClock(const hal::Clock& inner, LogWriter& writer) : inner_(inner), writer_(writer) {}
    Timestamp now() const override;

  private:
    const hal::Clock& inner_;
    LogWriter& writer_;
};

class RecordingAutopilotLink final : public hal::AutopilotLink {
  public:
    RecordingAutopilotLink(hal::AutopilotLink& inner, LogWriter& writer)
        : inner_(inner), writer_(writer) {}
    bool poll_state(hal::VehicleState& out) override;
    Status send_setpoint(const hal::Setpoint& setpoint) override;
    Status command(hal::AutopilotCommand command, double value) override;
    hal::LinkHealth health() const override;

  private:
    hal::AutopilotLink& inner_;
    LogWriter& writer_;
};

class RecordingTargetCameras final : public hal::TargetCameras {
  public:
    RecordingTargetCameras(hal::TargetCameras& inner, LogWriter& writer)
        : inner_(inner), writer_(writer) {}
    std::size_t poll(IVector<hal::TargetDetection>& out) override;
    Result<Eigen::Isometry3d> extrinsic(std::uint8_t camera_id) const override;

  private:
    hal::TargetCameras& inner_;
    LogWriter& writer_;
};

class RecordingDepthCamera final : public hal::DepthCamera {
  public:
    RecordingDepthCamera(hal::DepthCamera& inner, LogWriter& writer, int pixel_skip)
        : inner_(inner), writer_(writer), pixel_skip_(pixel_skip) {}
    bool poll(map::DepthFrame& out) override;
    Eigen::Isometry3d extrinsic() const override;

  private:
    hal::DepthCamera& inner_;
    LogWriter& writer_;
    int pixel_skip_;
};

// Records each cycle, then tells `next` (may be null).
class RecordingObserver final : public tracker::CycleObserver {
  public:
    RecordingObserver(LogWriter& writer, tracker::CycleObserver* next)
        : writer_(writer), next_(next) {}
    void on_cycle(const tracker::CycleStatus& status) override;
    void set_next(tracker::CycleObserver* next) { next_ = next; }

  private:
    LogWriter& writer_;
    tracker::CycleObserver* next_;
};

// Inputs given to the tracker directly, outside hal.
void record_external_prediction(LogWriter& writer, const predict::TargetPrediction& prediction,
                                Timestamp now);
void record_tracker_command(LogWriter& writer, TrackerCommand command);
void record_planner_failure(LogWriter& writer, Timestamp until);

// Everything a binary needs to record one flight: open() writes the header (this board, the
// parameters) and builds the decorators; hand clock()/link()/cameras()/depth() to the
// FlightStack and observer() to set_observer().
class FlightRecorder {
  public:
    struct Options {
        std::string path;
        std::string source;  // the binary's name, for the header
        std::uint64_t budget_bytes = kDefaultBudgetBytes;
        BoardIdentity board = this_board();  // tests record other boards to test refusal
    };

    bool open(const Options& options, const Params& params, const hal::Clock& clock,
              hal::AutopilotLink& link, hal::TargetCameras& cameras, hal::DepthCamera* depth,
              hal::Log* log, std::string& error);
    void close() { writer_.close(); }

    const hal::Clock& clock() { return *clock_; }
    hal::AutopilotLink& link() { return *link_; }
    hal::TargetCameras& cameras() { return *cameras_; }
    hal::DepthCamera* depth() { return depth_.get(); }
    tracker::CycleObserver* observer(tracker::CycleObserver* next) {
        observer_->set_next(next);
        return observer_.get();
    }
    // Tracker inputs outside hal: record, then apply.
    template <typename Tracker>
    void command(Tracker& tracker, TrackerCommand command) {
        record_tracker_command(writer_, command);
        tracker.command(command);
    }
    template <typename Tracker>
    void external_prediction(Tracker& tracker, const predict::TargetPrediction& p, Timestamp now) {
        record_external_prediction(writer_, p, now);
        tracker.set_external_prediction(p, now);
    }
    LogWriter& writer() { return writer_; }

  private:
    LogWriter writer_;
    std::unique_ptr<RecordingClock> clock_;
    std::unique_ptr<RecordingAutopilotLink> link_;
    std::unique_ptr<RecordingTargetCameras> cameras_;
    std::unique_ptr<RecordingDepthCamera> depth_;
    std::unique_ptr<RecordingObserver> observer_;
};

// Builds the flight stack over the recorder's decorators when there is a recorder (--log), else
// over the plain hal objects: the one choice kestrel_sim and kestrel_flight both make.
template <typename Stack>
std::unique_ptr<Stack> make_stack(FlightRecorder* recorder, const hal::Clock& clock,
                                  hal::AutopilotLink& link, hal::TargetCameras& cameras,
                                  hal::DepthCamera* depth, hal::Log* log) {
    if (recorder == nullptr) return std::make_unique<Stack>(clock, link, cameras, depth, log);
    return std::make_unique<Stack>(recorder->clock(), recorder->link(), recorder->cameras(),
                                   recorder->depth(), log);
}

}  // namespace kestrel::flightlog
