#include "platform_linux/log/log_format.hpp"

#include <cstdio>

#include "board_config.hpp"
#include "tracker/flight_stack.hpp"
#include "tracker/tracker_capacities.hpp"

namespace kestrel::flightlog {

const char* to_string(RecordType type) {
    switch (type) {
        case RecordType::kHeader:
            return "header";
        case RecordType::kClock:
            return "clock";
        case RecordType::kVehicleState:
            return "vehicle_state";
        case RecordType::kLinkHealth:
            return "link_health";
        case RecordType::kDetections:
            return "detections";
        case RecordType::kCameraExtrinsic:
            return "camera_extrinsic";
        case RecordType::kDepthFrame:
            return "depth_frame";
        case RecordType::kDepthExtrinsic:
            return "depth_extrinsic";
        case RecordType::kExternalPrediction:
            return "external_prediction";
        case RecordType::kTrackerCommand:
            return "tracker_command";
        case RecordType::kPlannerFailure:
            return "planner_failure";
        case RecordType::kCycle:
            return "cycle";
        case RecordType::kSetpoint:
            return "setpoint";
        case RecordType::kAutopilotCommand:
            return "autopilot_command";
        case RecordType::kSimWorld:
            return "sim_world";
        case RecordType::kSimSample:
            return "sim_sample";
        case RecordType::kSimSummary:
            return "sim_summary";
        case RecordType::kBudgetReached:
            return "budget_reached";
        case RecordType::kEnd:
            return "end";
    }
    return "?";
}

bool is_input(RecordType t) {
    const auto v = static_cast<std::uint8_t>(t);
    return v >= 10 && v <= 19;
}
bool is_decision(RecordType t) {
    const auto v = static_cast<std::uint8_t>(t);
    return v >= 40 && v <= 42;
}
bool is_known(std::uint8_t v) {
    return v == 1 || (v >= 10 && v <= 19) || (v >= 40 && v <= 42) || (v >= 70 && v <= 72) ||
           v == 90 || v == 91;
}

std::uint64_t BoardIdentity::fingerprint() const {
    std::uint64_t h = 0xcbf29ce484222325ull;
    for (const char c : capacities) {
        h ^= static_cast<std::uint8_t>(c);
        h *= 0x100000001b3ull;
    }
    return h;
}

BoardIdentity this_board() {
    using C = tracker::BoardCapacities;
    const tracker::TaskRates r;
    char text[640];
    std::snprintf(text, sizeof text,
                  "observations=%zu;map_xy=%zu;map_z=%zu;map_rays=%zu;search_nodes=%zu;open=%zu;"
                  "grid_nodes=%zu;cubes=%zu;pieces=%zu;lbfgs_dim=%zu;lbfgs_hist=%zu;poses=%zu;"
                  "path=%zu;detections_per_poll=%zu;hz=%u,%u,%u,%u,%u;budget_us=%u,%u,%u,%u,%u;",
                  C::kObservations, C::kMapCellsXY, C::kMapCellsZ, C::kMapRays, C::kSearchNodes,
                  C::kOpenList, C::kGridNodes, C::kCorridorCubes, C::kTrajectoryPieces,
                  C::kLbfgsDimension, C::kLbfgsHistory, C::kPoseHistory, C::kPathPoints,
                  tracker::kDetectionsPerPoll, r.link_hz, r.sense_hz, r.plan_hz, r.setpoint_hz,
                  r.health_hz, r.link_budget_us, r.sense_budget_us, r.plan_budget_us,
                  r.setpoint_budget_us, r.health_budget_us);
    return BoardIdentity{board::kName, text};
}

std::string params_to_text(const Params& params) {
    std::string out;
    char line[160];
    for (std::size_t i = 0; i < param_count(); ++i) {
        const ParamSpec& spec = param_spec(i);
        const double v = param_value(params, i);
        if (spec.type == ParamType::kDouble)
            std::snprintf(line, sizeof line, "%s %.17g\n", spec.name, v);
        else if (spec.type == ParamType::kBool)
            std::snprintf(line, sizeof line, "%s %s\n", spec.name, v != 0.0 ? "true" : "false");
        else
            std::snprintf(line, sizeof line, "%s %lld\n", spec.name, static_cast<long long>(v));
        out += line;
    }
    return out;
}

void encode_header(ByteWriter& w, const LogHeader& h) {
    w.str(h.board.name);
    w.str(h.board.capacities);
    w.u64(h.board.fingerprint());
    w.str(h.source);
    w.str(h.params_text);
    w.u8(h.has_depth ? 1 : 0);
    w.i32(h.pixel_skip);
}
bool decode_header(ByteReader& r, LogHeader& h) {
    h.board.name = r.str();
    h.board.capacities = r.str();
    const std::uint64_t fingerprint = r.u64();
    h.source = r.str();
    h.params_text = r.str();
    h.has_depth = r.u8() != 0;
    h.pixel_skip = r.i32();
    return !r.failed() && fingerprint == h.board.fingerprint() && h.pixel_skip >= 1;
}

void encode_vehicle_state(ByteWriter& w, bool has, const hal::VehicleState& s) {
    w.u8(has ? 1 : 0);
    if (!has) return;
    w.time(s.stamp);
    w.vec3(s.position);
    w.vec3(s.velocity);
    w.quat(s.orientation);
    w.vec3(s.angular_rate);
    w.u8(s.reset_counter);
    w.u8(s.armed ? 1 : 0);
    w.u8(static_cast<std::uint8_t>(s.mode));
    w.f64(s.battery_remaining);
}
bool decode_vehicle_state(ByteReader& r, bool& has, hal::VehicleState& s) {
    has = r.u8() != 0;
    if (has) {
        s.stamp = r.time();
        s.position = r.vec3();
        s.velocity = r.vec3();
        s.orientation = r.quat();
        s.angular_rate = r.vec3();
        s.reset_counter = r.u8();
        s.armed = r.u8() != 0;
        s.mode = static_cast<hal::FlightMode>(r.u8());
        s.battery_remaining = r.f64();
    }
    return !r.failed();
}

void encode_link_health(ByteWriter& w, const hal::LinkHealth& h) {
    w.u8(h.connected ? 1 : 0);
    w.time(h.last_heartbeat);
    w.time(h.last_state);
    w.u64(h.frames_received);
    w.u64(h.frames_dropped);
}
bool decode_link_health(ByteReader& r, hal::LinkHealth& h) {
    h.connected = r.u8() != 0;
    h.last_heartbeat = r.time();
    h.last_state = r.time();
    h.frames_received = r.u64();
    h.frames_dropped = r.u64();
    return !r.failed();
}

void encode_detection(ByteWriter& w, const hal::TargetDetection& d) {
    w.u8(d.camera_id);
    w.time(d.stamp);
    w.u16(d.tag_id);
    w.vec3(d.position);
    w.quat(d.orientation);
}
hal::TargetDetection decode_detection(ByteReader& r) {
    hal::TargetDetection d;
    d.camera_id = r.u8();
    d.stamp = r.time();
    d.tag_id = r.u16();
    d.position = r.vec3();
    d.orientation = r.quat();
    return d;
}

void encode_prediction(ByteWriter& w, const predict::TargetPrediction& p, Timestamp now) {
    w.time(now);
    w.time(p.reference());
    w.i32(p.degree());
    for (int i = 0; i < p.coefficients().size(); ++i) w.f64(p.coefficients().data()[i]);
    w.time(p.valid_from());
    w.time(p.valid_until());
    w.u8(static_cast<std::uint8_t>(p.quality()));
}
bool decode_prediction(ByteReader& r, predict::TargetPrediction& p, Timestamp& now) {
    now = r.time();
    const Timestamp reference = r.time();
    const int degree = r.i32();
    predict::TargetPrediction::Coefficients c;
    for (int i = 0; i < c.size(); ++i) c.data()[i] = r.f64();
    const Timestamp from = r.time();
    const Timestamp until = r.time();
    const auto quality = static_cast<predict::PredictionQuality>(r.u8());
    if (r.failed() || degree < 0 || degree > predict::TargetPrediction::kMaxDegree) return false;
    p.set(reference, degree, c, from, until, quality);
    return true;
}

void encode_cycle(ByteWriter& w, const tracker::CycleStatus& s) {
    w.time(s.stamp);
    w.u8(static_cast<std::uint8_t>(s.state));
    w.u8(static_cast<std::uint8_t>(s.reason));
    w.u8(static_cast<std::uint8_t>(s.outcome));
    w.u8(s.safety_ok ? 1 : 0);
    w.u8(static_cast<std::uint8_t>(s.search));
    w.u8(static_cast<std::uint8_t>(s.grid));
    w.u8(static_cast<std::uint8_t>(s.corridor));
    w.u8(static_cast<std::uint8_t>(s.backend));
    w.u8(static_cast<std::uint8_t>(s.validation));
    w.u32(s.expansions);
    w.u32(s.cubes);
    w.i32(s.backend_iterations);
    w.i32(s.pieces);
    w.f64(s.target_distance_m);
}
bool decode_cycle(ByteReader& r, tracker::CycleStatus& s) {
    s = tracker::CycleStatus{};
    s.stamp = r.time();
    s.state = static_cast<tracker::TrackerState>(r.u8());
    s.reason = static_cast<tracker::TransitionReason>(r.u8());
    s.outcome = static_cast<tracker::PlanOutcome>(r.u8());
    s.safety_ok = r.u8() != 0;
    s.search = static_cast<search::SearchStatus>(r.u8());
    s.grid = static_cast<search::GridStatus>(r.u8());
    s.corridor = static_cast<corridor::CorridorStatus>(r.u8());
    s.backend = static_cast<backend::BackendStatus>(r.u8());
    s.validation = static_cast<backend::ValidationFailure>(r.u8());
    s.expansions = r.u32();
    s.cubes = r.u32();
    s.backend_iterations = r.i32();
    s.pieces = r.i32();
    s.target_distance_m = r.f64();
    return !r.failed() && r.at_end();
}

void encode_setpoint(ByteWriter& w, const hal::Setpoint& s, Status returned) {
    w.time(s.stamp);
    w.vec3(s.position);
    w.vec3(s.velocity);
    w.vec3(s.acceleration);
    w.f64(s.yaw);
    w.f64(s.yaw_rate);
    w.u8(static_cast<std::uint8_t>(returned));
}
bool decode_setpoint(ByteReader& r, hal::Setpoint& s, Status& returned) {
    s.stamp = r.time();
    s.position = r.vec3();
    s.velocity = r.vec3();
    s.acceleration = r.vec3();
    s.yaw = r.f64();
    s.yaw_rate = r.f64();
    returned = static_cast<Status>(r.u8());
    return !r.failed() && r.at_end();
}

}  // namespace kestrel::flightlog
