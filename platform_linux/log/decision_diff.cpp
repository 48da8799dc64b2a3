#include "platform_linux/log/decision_diff.hpp"

#include <cstdio>
#include <cstring>

namespace kestrel::flightlog {

namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

std::string num(double v) {
    char text[40];
    std::snprintf(text, sizeof text, "%.17g", v);
    return text;
}

struct Differ {
    FieldDiff& out;
    bool found = false;
    void integer(const char* name, long long a, long long b,
                 const char* (*names)(long long) = nullptr) {
        if (found || a == b) return;
        found = true;
        out.field = name;
        out.recorded = names != nullptr ? names(a) : std::to_string(a);
        out.replayed = names != nullptr ? names(b) : std::to_string(b);
    }
    void real(const char* name, double a, double b) {
        if (found || same_bits(a, b)) return;
        found = true;
        out.field = name;
        out.recorded = num(a);
        out.replayed = num(b);
    }
    void vec(const char* name, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
        static const char* const kAxis[] = {".x", ".y", ".z"};
        for (int i = 0; i < 3 && !found; ++i) {
            real(name, a[i], b[i]);
            if (found) out.field += kAxis[i];
        }
    }
};

template <typename E>
std::string enum_text(long long v) {
    return std::to_string(v) + " (" + tracker::to_string(static_cast<E>(v)) + ")";
}

}  // namespace

bool diff_cycle(const tracker::CycleStatus& a, const tracker::CycleStatus& b, FieldDiff& out) {
    Differ d{out};
    d.integer("stamp_us", a.stamp.us(), b.stamp.us());
    d.integer("state", static_cast<long long>(a.state), static_cast<long long>(b.state));
    if (d.found) {
        out.recorded = enum_text<tracker::TrackerState>(static_cast<long long>(a.state));
        out.replayed = enum_text<tracker::TrackerState>(static_cast<long long>(b.state));
        return true;
    }
    d.integer("reason", static_cast<long long>(a.reason), static_cast<long long>(b.reason));
    d.integer("outcome", static_cast<long long>(a.outcome), static_cast<long long>(b.outcome));
    if (d.found && out.field == "outcome") {
        out.recorded = enum_text<tracker::PlanOutcome>(static_cast<long long>(a.outcome));
        out.replayed = enum_text<tracker::PlanOutcome>(static_cast<long long>(b.outcome));
        return true;
    }
    d.integer("safety_ok", a.safety_ok, b.safety_ok);
    d.integer("search", static_cast<long long>(a.search), static_cast<long long>(b.search));
    d.integer("grid", static_cast<long long>(a.grid), static_cast<long long>(b.grid));
    d.integer("corridor", static_cast<long long>(a.corridor), static_cast<long long>(b.corridor));
    d.integer("backend", static_cast<long long>(a.backend), static_cast<long long>(b.backend));
    d.integer("validation", static_cast<long long>(a.validation),
              static_cast<long long>(b.validation));
    d.integer("expansions", a.expansions, b.expansions);
    d.integer("cubes", a.cubes, b.cubes);
    d.integer("backend_iterations", a.backend_iterations, b.backend_iterations);
    d.integer("pieces", a.pieces, b.pieces);
    d.real("target_distance_m", a.target_distance_m, b.target_distance_m);
    return d.found;
}

bool diff_setpoint(const hal::Setpoint& a, const hal::Setpoint& b, FieldDiff& out) {
    Differ d{out};
    d.integer("stamp_us", a.stamp.us(), b.stamp.us());
    d.vec("position", a.position, b.position);
    d.vec("velocity", a.velocity, b.velocity);
    d.vec("acceleration", a.acceleration, b.acceleration);
    d.real("yaw", a.yaw, b.yaw);
    d.real("yaw_rate", a.yaw_rate, b.yaw_rate);
    return d.found;
}

}  // namespace kestrel::flightlog
