// The tracking manager's states, why it changed state, how a planning cycle ended, and the
// compact per-cycle status record that logs and reports are made of.
#pragma once

#include <cstddef>
#include <cstdint>

#include "backend/backend_status.hpp"
#include "base/time.hpp"
#include "corridor/corridor.hpp"
#include "search/grid_types.hpp"
#include "search/search_types.hpp"

namespace kestrel::tracker {

// What an operator (ground station, command line, mission script) asks of the tracker.
enum class TrackerCommand : std::uint8_t { kTakeoff, kStartTracking, kStopTracking, kLand };

enum class TrackerState : std::uint8_t {
    kIdle,           // on the ground, not commanding
    kTakeoff,        // arming, entering offboard, climbing to the tracking height
    kWaitForTarget,  // hovering until the target has been seen enough to predict
    kTracking,       // the paper's pipeline at the plan rate
    kRelocating,     // target lost briefly: fly to where it was last seen and along its path
    kHold,           // target lost for long, or tracking stopped: stop and hover, keep looking
    kEmergency,      // the committed trajectory collides and no valid plan exists: brake
    kLand,           // landing (commanded, low battery, link trouble, end of mission)
    kPilotControl,   // a pilot took over: Kestrel sends nothing until commanded again
    kCount
};
const char* to_string(TrackerState state);

enum class TransitionReason : std::uint8_t {
    kNone,
    kCommand,         // a start / stop / take-off / land command
    kAirborne,        // take-off height reached
    kTargetSeen,      // a prediction exists from fresh detections
    kTargetLost,      // relocate timeout
    kTargetLostLong,  // hold timeout
    kCollisionAhead,  // the committed trajectory hits newly seen obstacles
    kPlanRecovered,   // a valid plan again after an emergency
    kStopped,         // braking finished
    kLinkLost,        // the autopilot link reports trouble
    kLowBattery,
    kPilotOverride,  // the autopilot left offboard without being told
    kLanded,
    kEstimatorReset,
    kCount
};
const char* to_string(TransitionReason reason);

// How one planning cycle ended.
enum class PlanOutcome : std::uint8_t {
    kNotPlanned,    // the state does not plan this cycle
    kCommitted,     // a validated trajectory was stitched in
    kNoPrediction,  // nothing to plan towards
    kSearchFailed,  // the front end gave nothing usable
    kCorridorFailed,
    kBackendFailed,     // the back-end's answer failed validation (or the solve failed)
    kTooCloseToTarget,  // validated but passes nearer the target than allowed
    kNoSafeStop,        // validated, but a brake from its end state would not stay free
    kBrakeCommitted,    // a braking trajectory was committed instead
    kEscapeCommitted,   // started inside an obstacle's margin: a move out of it was committed
    kCount
};
const char* to_string(PlanOutcome outcome);

// Reasons input was thrown away by the tracker itself (the predictor, pose history and map
// keep their own counters).
enum class TrackerReject : std::uint8_t {
    kDetectionLate,    // older than the pose history or the age limit
    kDetectionFuture,  // newer than the newest pose allows
    kDetectionNotFinite,
    kDetectionUnknownCamera,
    kDepthNoPose,  // no pose at the frame's time
    kStateNotFinite,
    kCount
};
const char* to_string(TrackerReject reason);

// "FROM -> TO (reason)" into `out` (always terminated, truncated to `capacity`).
void describe_transition(TrackerState from, TrackerState to, TransitionReason reason, char* out,
                         std::size_t capacity);

// One planning cycle, for logs and reports. Stage times come from the tracker's stopwatch
// clock (zero under a lockstep clock), work counters from the stages themselves.
struct CycleStatus {
    Timestamp stamp;
    TrackerState state = TrackerState::kIdle;
    TransitionReason reason = TransitionReason::kNone;  // of the last transition
    PlanOutcome outcome = PlanOutcome::kNotPlanned;
    bool safety_ok = true;  // the committed trajectory was collision-free at the cycle's start
    bool guided = false;    // planned along a grid path (the vehicle was stuck)
    search::SearchStatus search = search::SearchStatus::kNoPath;
    search::GridStatus grid = search::GridStatus::kNoPath;
    corridor::CorridorStatus corridor = corridor::CorridorStatus::kInvalidInput;
    backend::BackendStatus backend = backend::BackendStatus::kBadInput;
    backend::ValidationFailure validation = backend::ValidationFailure::kNone;
    std::uint32_t expansions = 0;
    std::uint32_t cubes = 0;
    std::int32_t backend_iterations = 0;
    std::int32_t pieces = 0;
    std::int64_t predict_us = 0;
    std::int64_t front_us = 0;  // search + corridor
    std::int64_t back_us = 0;
    std::int64_t total_us = 0;
    double target_distance_m = -1.0;  // horizontal, to the predicted target; < 0 unknown
};

}  // namespace kestrel::tracker
