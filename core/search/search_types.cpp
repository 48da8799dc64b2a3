#include "search/search_types.hpp"

namespace kestrel::search {

const char* to_string(SearchStatus status) {
    switch (status) {
        case SearchStatus::kReachedGoal:
            return "reached_goal";
        case SearchStatus::kReachedHorizon:
            return "reached_horizon";
        case SearchStatus::kBudgetExhausted:
            return "budget_exhausted";
        case SearchStatus::kPoolExhausted:
            return "pool_exhausted";
        case SearchStatus::kNoPath:
            return "no_path";
        case SearchStatus::kStartOccupied:
            return "start_occupied";
        case SearchStatus::kInvalidInput:
            return "invalid_input";
    }
    return "unknown";
}

double KinodynamicPath::duration() const {
    double total = 0.0;
    for (const Segment& s : segments) total += s.duration;
    return total;
}

const Segment& KinodynamicPath::locate(double t, double& local) const {
    KESTREL_CHECK(!segments.empty());
    double start = 0.0;
    for (std::size_t i = 0; i + 1 < segments.size(); ++i) {
        if (t < start + segments[i].duration) {
            local = t > start ? t - start : 0.0;
            return segments[i];
        }
        start += segments[i].duration;
    }
    const Segment& last = segments.back();
    local = t - start;
    if (local < 0.0) local = 0.0;
    if (local > last.duration) local = last.duration;
    return last;
}

Eigen::Vector3d KinodynamicPath::position(double t) const {
    if (segments.empty()) return origin;
    double local = 0.0;
    const Segment& s = locate(t, local);
    return s.position(local);
}

Eigen::Vector3d KinodynamicPath::velocity(double t) const {
    if (segments.empty()) return Eigen::Vector3d::Zero();
    double local = 0.0;
    const Segment& s = locate(t, local);
    return s.velocity(local);
}

Eigen::Vector3d KinodynamicPath::acceleration(double t) const {
    if (segments.empty()) return Eigen::Vector3d::Zero();
    double local = 0.0;
    const Segment& s = locate(t, local);
    return s.acceleration(local);
}

}  // namespace kestrel::search
