#include "tracker/tracker_types.hpp"

namespace kestrel::tracker {

const char* to_string(TrackerState state) {
    switch (state) {
        case TrackerState::kIdle:
            return "IDLE";
        case TrackerState::kTakeoff:
            return "TAKEOFF";
        case TrackerState::kWaitForTarget:
            return "WAIT_FOR_TARGET";
        case TrackerState::kTracking:
            return "TRACKING";
        case TrackerState::kRelocating:
            return "RELOCATING";
        case TrackerState::kHold:
            return "HOLD";
        case TrackerState::kEmergency:
            return "EMERGENCY";
        case TrackerState::kLand:
            return "LAND";
        case TrackerState::kPilotControl:
            return "PILOT_CONTROL";
        case TrackerState::kCount:
            break;
    }
    return "?";
}

const char* to_string(TransitionReason reason) {
    switch (reason) {
        case TransitionReason::kNone:
            return "none";
        case TransitionReason::kCommand:
            return "command";
        case TransitionReason::kAirborne:
            return "airborne";
        case TransitionReason::kTargetSeen:
            return "target seen";
        case TransitionReason::kTargetLost:
            return "target lost";
        case TransitionReason::kTargetLostLong:
            return "target lost for long";
        case TransitionReason::kCollisionAhead:
            return "collision ahead";
        case TransitionReason::kPlanRecovered:
            return "plan recovered";
        case TransitionReason::kStopped:
            return "stopped";
        case TransitionReason::kLinkLost:
            return "link lost";
        case TransitionReason::kLowBattery:
            return "low battery";
        case TransitionReason::kPilotOverride:
            return "pilot override";
        case TransitionReason::kLanded:
            return "landed";
        case TransitionReason::kEstimatorReset:
            return "estimator reset";
        case TransitionReason::kCount:
            break;
    }
    return "?";
}

const char* to_string(PlanOutcome outcome) {
    switch (outcome) {
        case PlanOutcome::kNotPlanned:
            return "not planned";
        case PlanOutcome::kCommitted:
            return "committed";
        case PlanOutcome::kNoPrediction:
            return "no prediction";
        case PlanOutcome::kSearchFailed:
            return "search failed";
        case PlanOutcome::kCorridorFailed:
            return "corridor failed";
        case PlanOutcome::kBackendFailed:
            return "back-end failed";
        case PlanOutcome::kTooCloseToTarget:
            return "too close to target";
        case PlanOutcome::kNoSafeStop:
            return "no safe stop";
        case PlanOutcome::kBrakeCommitted:
            return "brake committed";
        case PlanOutcome::kEscapeCommitted:
            return "escape committed";
        case PlanOutcome::kCount:
            break;
    }
    return "?";
}

const char* to_string(TrackerReject reason) {
    switch (reason) {
        case TrackerReject::kDetectionLate:
            return "detection late";
        case TrackerReject::kDetectionFuture:
            return "detection from the future";
        case TrackerReject::kDetectionNotFinite:
            return "detection not finite";
        case TrackerReject::kDetectionUnknownCamera:
            return "detection from unknown camera";
        case TrackerReject::kDepthNoPose:
            return "depth frame without pose";
        case TrackerReject::kStateNotFinite:
            return "vehicle state not finite";
        case TrackerReject::kCount:
            break;
    }
    return "?";
}

void describe_transition(TrackerState from, TrackerState to, TransitionReason reason, char* out,
                         std::size_t capacity) {
    if (capacity == 0) return;
    std::size_t n = 0;
    const auto append = [&](const char* text) {
        while (*text != '\0' && n + 1 < capacity) out[n++] = *text++;
    };
    append(to_string(from));
    append(" -> ");
    append(to_string(to));
    append(" (");
    append(to_string(reason));
    append(")");
    out[n] = '\0';
}

}  // namespace kestrel::tracker
