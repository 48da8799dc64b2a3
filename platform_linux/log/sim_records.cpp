#include "platform_linux/log/sim_records.hpp"

#include "tracker/tracker_types.hpp"

namespace kestrel::flightlog {

void record_sim_world(LogWriter& writer, const std::string& name, const sim::World& world) {
    if (!writer.recording()) return;
    ByteWriter w(writer.begin_record());
    w.str(name);
    w.vec3(world.config().bounds_min);
    w.vec3(world.config().bounds_max);
    w.u32(static_cast<std::uint32_t>(world.obstacles().size()));
    for (const sim::Obstacle& o : world.obstacles()) {
        w.u8(static_cast<std::uint8_t>(o.shape));
        w.f64(o.center.x());
        w.f64(o.center.y());
        w.f64(o.radius);
        w.f64(o.half_size.x());
        w.f64(o.half_size.y());
        w.f64(o.z_min);
        w.f64(o.z_max);
    }
    writer.commit(RecordType::kSimWorld);
}

void record_sim_sample(LogWriter& writer, const sim::TraceSample& s) {
    if (!writer.recording()) return;
    ByteWriter w(writer.begin_record());
    w.f64(s.t);
    w.vec3(s.target);
    w.vec3(s.vehicle);
    w.i32(s.state);
    w.f64(s.horizontal_distance);
    w.u8(s.target_visible ? 1 : 0);
    w.f64(s.clearance);
    w.f64(s.yaw);
    writer.commit(RecordType::kSimSample);
}

void record_sim_summary(LogWriter& writer, const nlohmann::json& report) {
    if (!writer.recording()) return;
    ByteWriter w(writer.begin_record());
    w.str(report.dump());
    writer.commit(RecordType::kSimSummary);
}

bool add_side_record(const Record& record, SimSideData& data) {
    ByteReader r = record.reader();
    switch (record.type) {
        case RecordType::kSimWorld: {
            data.trace.name = r.str();
            data.trace.bounds_min = r.vec3();
            data.trace.bounds_max = r.vec3();
            const std::uint32_t n = r.u32();
            data.trace.obstacles.clear();
            for (std::uint32_t i = 0; i < n && !r.failed(); ++i) {
                sim::Obstacle o;
                o.shape = static_cast<sim::ObstacleShape>(r.u8());
                o.center.x() = r.f64();
                o.center.y() = r.f64();
                o.radius = r.f64();
                o.half_size.x() = r.f64();
                o.half_size.y() = r.f64();
                o.z_min = r.f64();
                o.z_max = r.f64();
                data.trace.obstacles.push_back(o);
            }
            data.trace.state_names.clear();
            for (int s = 0; s < static_cast<int>(tracker::TrackerState::kCount); ++s)
                data.trace.state_names.emplace_back(
                    tracker::to_string(static_cast<tracker::TrackerState>(s)));
            data.has_world = !r.failed();
            return !r.failed();
        }
        case RecordType::kSimSample: {
            sim::TraceSample s;
            s.t = r.f64();
            s.target = r.vec3();
            s.vehicle = r.vec3();
            s.state = r.i32();
            s.horizontal_distance = r.f64();
            s.target_visible = r.u8() != 0;
            s.clearance = r.f64();
            s.yaw = r.f64();
            if (!r.failed()) data.trace.samples.push_back(s);
            return !r.failed();
        }
        case RecordType::kSimSummary: {
            const std::string text = r.str();
            if (r.failed()) return false;
            data.summary = nlohmann::json::parse(text, nullptr, false);
            data.has_summary = !data.summary.is_discarded();
            return data.has_summary;
        }
        default:
            return false;
    }
}

}  // namespace kestrel::flightlog
