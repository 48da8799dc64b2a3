// What the kinodynamic search takes and returns: states, the target's future, the path of
// cubic segments (primitives have zero jerk; the analytic expansion does not), status, counters.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>

#include "base/static_vector.hpp"
#include "corridor/path_curve.hpp"

namespace kestrel::search {

// An expansion limit that leaves a search's configured budget as it is (the searches of one
// planning cycle pass what is left of a shared budget instead).
inline constexpr std::uint32_t kNoExpansionLimit = 0xFFFFFFFFu;

enum class SearchStatus : std::uint8_t {
    kReachedGoal,      // complete: a node came within the goal radius or an OBVP reached x_g
    kReachedHorizon,   // complete: a node S_t deep was popped
    kBudgetExhausted,  // partial: the expansion budget ran out; path to the best node
    kPoolExhausted,    // partial: node pool, open list or visited hash full; best node
    kNoPath,           // partial: the open list emptied; best node (maybe only the start)
    kStartOccupied,    // no path; `escape_point` holds the nearest free voxel when found
    kInvalidInput,     // NaN/Inf in the start or the target future; nothing planned
};

const char* to_string(SearchStatus status);
// Goal or horizon reached (the path is not a partial answer).
inline bool is_complete(SearchStatus s) {
    return s == SearchStatus::kReachedGoal || s == SearchStatus::kReachedHorizon;
}

struct KinoState {
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
    Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
};

// The target's future in seconds after the search starts (tau = 0 is "now", x_tc).
class TargetFuture {
  public:
    virtual Eigen::Vector3d position_at(double tau) const = 0;
    virtual Eigen::Vector3d velocity_at(double tau) const = 0;

  protected:
    ~TargetFuture() = default;
};

// p(t) = p0 + v0 t + a0 t^2/2 + jerk t^3/6 on [0, duration].
struct Segment {
    Eigen::Vector3d p0 = Eigen::Vector3d::Zero();
    Eigen::Vector3d v0 = Eigen::Vector3d::Zero();
    Eigen::Vector3d a0 = Eigen::Vector3d::Zero();
    Eigen::Vector3d jerk = Eigen::Vector3d::Zero();
    double duration = 0.0;

    Eigen::Vector3d position(double t) const {
        return p0 + v0 * t + a0 * (0.5 * t * t) + jerk * (t * t * t / 6.0);
    }
    Eigen::Vector3d velocity(double t) const { return v0 + a0 * t + jerk * (0.5 * t * t); }
    Eigen::Vector3d acceleration(double t) const { return a0 + jerk * t; }
};

// Long enough for S_t / (dT_m / n_t) + n_t primitives and one analytic segment at the largest
// values the config validation accepts.
inline constexpr std::size_t kMaxPathSegments = 64;

class KinodynamicPath : public corridor::PathCurve {
  public:
    StaticVector<Segment, kMaxPathSegments> segments;
    double speed_limit = 0.0;  // |v| never exceeds this on the path (checked per segment)
    // Where an empty path (a partial answer that never left the start) stays.
    Eigen::Vector3d origin = Eigen::Vector3d::Zero();

    void clear() {
        segments.clear();
        speed_limit = 0.0;
    }
    double duration() const override;
    Eigen::Vector3d position(double t) const override;
    double speed_bound() const override { return speed_limit; }
    Eigen::Vector3d velocity(double t) const;
    Eigen::Vector3d acceleration(double t) const;

  private:
    // Segment containing t (clamped) and the local time inside it; segments must not be empty.
    const Segment& locate(double t, double& local) const;
};

struct SearchCounters {
    std::uint32_t expansions = 0;        // nodes expanded (the budgeted work)
    std::uint32_t nodes_used = 0;        // pool entries used
    std::uint32_t primitives = 0;        // children generated
    std::uint32_t collision_checks = 0;  // map queries (is_free / is_box_free)
    std::uint32_t analytic_attempts = 0;
    std::uint32_t open_high_water = 0;
};

struct SearchResult {
    SearchStatus status = SearchStatus::kNoPath;
    KinodynamicPath path;
    KinoState end_state;  // the path's end; within the limits by construction
    SearchCounters counters;
    bool has_escape_point = false;
    Eigen::Vector3d escape_point = Eigen::Vector3d::Zero();
};

}  // namespace kestrel::search
