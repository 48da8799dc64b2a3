// Fault injection in the simulator (docs/faults.md): the FaultInjector knows which faults are
// active at the current mission time, triggers the one-shot ones (heartbeat loss, odometry
// jump, planner failure) and counts what each fault did; FaultyTargetCameras and
// FaultyDepthCamera (fault_sensors.hpp) apply the sensor faults between the simulated sensors
// and the flight stack. Seeded from the scenario's seed; with no fault active nothing is drawn
// or changed, so a scenario without faults flies exactly as before.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "base/rng.hpp"
#include "base/time.hpp"
#include "hal/target_cameras.hpp"
#include "map/map_frames.hpp"
#include "platform_linux/sim/fault_spec.hpp"
#include "predict/observation.hpp"
#include "tracker/tracker_types.hpp"

namespace kestrel::sim {

class SimAutopilot;

// What one fault did.
struct FaultActivity {
    FaultSpec spec;
    std::uint64_t acted = 0;  // detections dropped / moved / hidden, depth frames dropped or
                              // corrupted, 1 for a triggered one-shot (link loss, jump, planner)
    std::uint64_t readings_invalidated = 0;  // depth_nan: readings set invalid
};

// What Kestrel counted over the mission (the tracker, predictor and map counters, the link
// health the tracker saw).
struct FaultCounted {
    std::uint64_t detections_used = 0;
    std::vector<std::pair<std::string, std::uint64_t>>
        detection_rejects;                    // "tracker.*", "predictor.*"
    std::uint64_t depth_frames = 0;           // handed to the map
    std::uint64_t depth_frames_deferred = 0;  // taking off with no target to mask yet
    std::vector<std::pair<std::string, std::uint64_t>> map_rejects;
    std::uint64_t link_losses = 0;          // link health going from connected to not
    std::uint64_t link_frames_dropped = 0;  // autopilot frames that did not arrive
    std::uint64_t estimator_resets = 0;
    std::uint64_t plans_failed = 0;
    std::uint64_t plans_failed_injected = 0;
    std::uint64_t brakes = 0;

    // 0 when `name` is not in `list`.
    static std::uint64_t get(const std::vector<std::pair<std::string, std::uint64_t>>& list,
                             const std::string& name);
};

struct FaultTransition {
    double t = 0.0;  // mission time of the planning cycle
    tracker::TrackerState from = tracker::TrackerState::kIdle;
    tracker::TrackerState to = tracker::TrackerState::kIdle;
    tracker::TransitionReason reason = tracker::TransitionReason::kNone;
};

struct FaultReport {
    std::vector<FaultActivity> faults;
    FaultCounted counted;
    std::vector<FaultTransition> transitions;  // every state change after take-off
    double max_speed_mps = 0.0;                // the vehicle's true speed, after take-off
};

class FaultInjector {
  public:
    FaultInjector(const std::vector<FaultSpec>& faults, std::uint64_t seed);

    bool empty() const { return report_.faults.empty(); }

    // Once per tick, after the autopilot has stepped to `now`. Before take-off (`started`
    // false) no fault acts. `fail_planner(until)` forwards to Tracker::inject_planner_failure.
    void step(bool started, double mission_t, Timestamp now, SimAutopilot& autopilot,
              const std::function<void(Timestamp)>& fail_planner);
    // Every planning cycle (state changes) and tick (link health, true speed).
    void on_cycle(const tracker::CycleStatus& status);
    void observe(bool link_connected, double true_speed);

    // Sensor faults, at the current mission time. False: the detection is lost; it may also
    // be moved (an outlier).
    bool filter_detection(hal::TargetDetection& detection);
    bool drop_depth_frame();
    bool depth_corruption_active() const;
    // Sets a share of the non-zero readings of `depth_mm` (count pixels) to 0 (the hal
    // encoding of NaN / invalid); returns how many.
    std::uint64_t corrupt_depth(std::uint16_t* depth_mm, std::size_t count);

    FaultReport& report() { return report_; }
    const FaultReport& report() const { return report_; }

  private:
    bool active(std::size_t i) const { return started_ && report_.faults[i].spec.active(t_); }

    FaultReport report_;
    std::vector<bool> triggered_;
    Rng detection_rng_;
    Rng depth_rng_;
    bool started_ = false;
    double t_ = 0.0;
    bool link_was_connected_ = false;
    bool have_state_ = false;
    tracker::TrackerState last_state_ = tracker::TrackerState::kIdle;
};

// The tracker's counters into `out` (a template: the tracker's capacities are the caller's).
template <typename TrackerT>
void collect_kestrel_counts(const TrackerT& tracker, FaultCounted& out) {
    const auto& c = tracker.counters();
    out.detections_used = c.detections_used;
    out.depth_frames = c.depth_frames;
    out.depth_frames_deferred = c.depth_frames_deferred;
    out.estimator_resets = c.estimator_resets;
    out.plans_failed = c.plans_failed;
    out.plans_failed_injected = c.plans_failed_injected;
    out.brakes = c.brakes;
    out.detection_rejects.clear();
    for (std::size_t r = 0; r < static_cast<std::size_t>(tracker::TrackerReject::kCount); ++r) {
        const auto reason = static_cast<tracker::TrackerReject>(r);
        out.detection_rejects.emplace_back(std::string("tracker.") + to_string(reason),
                                           tracker.rejects().get(reason));
    }
    const auto& predictor = tracker.predictor().rejects();
    for (std::size_t r = 0; r < static_cast<std::size_t>(predict::ObservationReject::kCount); ++r) {
        const auto reason = static_cast<predict::ObservationReject>(r);
        out.detection_rejects.emplace_back(std::string("predictor.") + to_string(reason),
                                           predictor.get(reason));
    }
    out.map_rejects.clear();
    const auto& map = tracker.occupancy().rejects();
    for (std::size_t r = 0; r < static_cast<std::size_t>(map::MapReject::kCount); ++r) {
        const auto reason = static_cast<map::MapReject>(r);
        out.map_rejects.emplace_back(to_string(reason), map.get(reason));
    }
}

}  // namespace kestrel::sim
