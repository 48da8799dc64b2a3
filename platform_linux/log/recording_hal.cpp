#include "platform_linux/log/recording_hal.hpp"

#include "platform_linux/log/depth_coding.hpp"

namespace kestrel::flightlog {

Timestamp RecordingClock::now() const {
    const Timestamp t = inner_.now();
    if (writer_.recording()) {
        ByteWriter w(writer_.begin_record());
        w.time(t);
        writer_.commit(RecordType::kClock);
    }
    return t;
}

bool RecordingAutopilotLink::poll_state(hal::VehicleState& out) {
    const bool has = inner_.poll_state(out);
    if (writer_.recording()) {
        ByteWriter w(writer_.begin_record());
        encode_vehicle_state(w, has, out);
        writer_.commit(RecordType::kVehicleState);
    }
    return has;
}

Status RecordingAutopilotLink::send_setpoint(const hal::Setpoint& setpoint) {
    const Status s = inner_.send_setpoint(setpoint);
    if (writer_.recording()) {
        ByteWriter w(writer_.begin_record());
        encode_setpoint(w, setpoint, s);
        writer_.commit(RecordType::kSetpoint);
    }
    return s;
}

Status RecordingAutopilotLink::command(hal::AutopilotCommand command, double value) {
    const Status s = inner_.command(command, value);
    if (writer_.recording()) {
        ByteWriter w(writer_.begin_record());
        w.u8(static_cast<std::uint8_t>(command));
        w.f64(value);
        w.u8(static_cast<std::uint8_t>(s));
        writer_.commit(RecordType::kAutopilotCommand);
    }
    return s;
}

hal::LinkHealth RecordingAutopilotLink::health() const {
    const hal::LinkHealth h = inner_.health();
    if (writer_.recording()) {
        ByteWriter w(writer_.begin_record());
        encode_link_health(w, h);
        writer_.commit(RecordType::kLinkHealth);
    }
    return h;
}

std::size_t RecordingTargetCameras::poll(IVector<hal::TargetDetection>& out) {
    const std::size_t before = out.size();
    const std::size_t n = inner_.poll(out);
    if (writer_.recording()) {
        ByteWriter w(writer_.begin_record());
        w.u32(static_cast<std::uint32_t>(n));
        for (std::size_t i = before; i < out.size(); ++i) encode_detection(w, out[i]);
        writer_.commit(RecordType::kDetections);
    }
    return n;
}

Result<Eigen::Isometry3d> RecordingTargetCameras::extrinsic(std::uint8_t camera_id) const {
    const Result<Eigen::Isometry3d> r = inner_.extrinsic(camera_id);
    if (writer_.recording()) {
        ByteWriter w(writer_.begin_record());
        w.u8(camera_id);
        w.u8(static_cast<std::uint8_t>(r.status()));
        if (r.ok()) w.iso(r.value());
        writer_.commit(RecordType::kCameraExtrinsic);
    }
    return r;
}

bool RecordingDepthCamera::poll(map::DepthFrame& out) {
    const bool has = inner_.poll(out);
    if (writer_.recording()) {
        ByteWriter w(writer_.begin_record());
        encode_depth_frame(w, has, out, pixel_skip_);
        writer_.commit(RecordType::kDepthFrame);
    }
    return has;
}

Eigen::Isometry3d RecordingDepthCamera::extrinsic() const {
    const Eigen::Isometry3d e = inner_.extrinsic();
    if (writer_.recording()) {
        ByteWriter w(writer_.begin_record());
        w.iso(e);
        writer_.commit(RecordType::kDepthExtrinsic);
    }
    return e;
}

void RecordingObserver::on_cycle(const tracker::CycleStatus& status) {
    if (writer_.recording()) {
        ByteWriter w(writer_.begin_record());
        encode_cycle(w, status);
        writer_.commit(RecordType::kCycle);
    }
    if (next_ != nullptr) next_->on_cycle(status);
}

void record_external_prediction(LogWriter& writer, const predict::TargetPrediction& prediction,
                                Timestamp now) {
    if (!writer.recording()) return;
    ByteWriter w(writer.begin_record());
    encode_prediction(w, prediction, now);
    writer.commit(RecordType::kExternalPrediction);
}

void record_tracker_command(LogWriter& writer, TrackerCommand command) {
    if (!writer.recording()) return;
    ByteWriter w(writer.begin_record());
    w.u8(static_cast<std::uint8_t>(command));
    writer.commit(RecordType::kTrackerCommand);
}

void record_planner_failure(LogWriter& writer, Timestamp until) {
    if (!writer.recording()) return;
    ByteWriter w(writer.begin_record());
    w.time(until);
    writer.commit(RecordType::kPlannerFailure);
}

bool FlightRecorder::open(const Options& options, const Params& params, const hal::Clock& clock,
                          hal::AutopilotLink& link, hal::TargetCameras& cameras,
                          hal::DepthCamera* depth, hal::Log* log, std::string& error) {
    LogHeader header;
    header.board = options.board;
    header.source = options.source;
    header.params_text = params_to_text(params);
    header.has_depth = depth != nullptr;
    header.pixel_skip = params.map_pixel_skip;
    if (!writer_.open(options.path, header, options.budget_bytes, log)) {
        error = writer_.error();
        return false;
    }
    clock_ = std::make_unique<RecordingClock>(clock, writer_);
    link_ = std::make_unique<RecordingAutopilotLink>(link, writer_);
    cameras_ = std::make_unique<RecordingTargetCameras>(cameras, writer_);
    if (depth != nullptr)
        depth_ = std::make_unique<RecordingDepthCamera>(*depth, writer_, params.map_pixel_skip);
    observer_ = std::make_unique<RecordingObserver>(writer_, nullptr);
    return true;
}

}  // namespace kestrel::flightlog
