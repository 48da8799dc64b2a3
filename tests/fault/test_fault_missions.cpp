// One short closed-loop mission per fault (docs/faults.md): nothing collides, the tracker
// makes the documented state transitions, and the counters record the fault.
#include <gtest/gtest.h>

#include <string>

#include "params/params.hpp"
#include "platform_linux/common/params_file.hpp"
#include "platform_linux/sim/mission.hpp"
#include "platform_linux/sim/mission_report.hpp"

namespace kestrel::sim {
namespace {

using tracker::TrackerState;
using tracker::TransitionReason;

Params board_params() {
    Params params;
    std::string error;
    EXPECT_TRUE(platform::load_params_file(platform::board_params_path(), params, error)) << error;
    return params;
}

// The docs/scenarios/faults examples' world, shorter: a 40-obstacle forest, a walking target.
Scenario scenario_with(const FaultSpec& fault, double seconds) {
    Scenario s = default_scenario();
    s.name = std::string("fault-") + to_string(fault.type);
    s.seed = 3;
    s.duration_s = seconds;
    s.world.random_forest->count = 40;
    s.target.random.mean_speed = 1.0;
    s.target.random.max_speed = 1.8;
    s.faults = {fault};
    return s;
}

FaultSpec fault(FaultType type, double start_s, double duration_s) {
    FaultSpec f;
    f.type = type;
    f.start_s = start_s;
    f.duration_s = duration_s;
    return f;
}

MissionResult fly(const Scenario& s, const Params& params = board_params()) {
    MissionOptions options;
    options.measure_time = false;
    options.keep_trace = false;
    return run_mission(s, params, options);
}

// The first transition into `to` at or after `after_t`; nullptr if none.
const FaultTransition* entered(const MissionResult& r, TrackerState to, double after_t = 0.0) {
    for (const FaultTransition& t : r.faults.transitions) {
        if (t.to == to && t.t >= after_t) return &t;
    }
    return nullptr;
}

// The state changes of a mission, for failure messages.
std::string transitions_text(const MissionResult& r) {
    std::string text;
    for (const FaultTransition& t : r.faults.transitions) {
        text += std::to_string(t.t) + " s " + to_string(t.from) + " -> " + to_string(t.to) + " (" +
                to_string(t.reason) + ")\n";
    }
    return text;
}

std::uint64_t rejects(const MissionResult& r, const char* name) {
    return FaultCounted::get(r.faults.counted.detection_rejects, name);
}

void expect_safe_flight(const MissionResult& r, double seconds) {
    EXPECT_TRUE(r.takeoff_completed);
    EXPECT_NEAR(r.duration_s, seconds, 0.01);
    EXPECT_EQ(r.collisions, 0);
    EXPECT_GT(r.min_clearance_m, 0.0);
    ASSERT_EQ(r.faults.faults.size(), 1u);
    EXPECT_GT(r.faults.faults[0].acted, 0u);
}

TEST(FaultMission, DetectionDropoutKeepsTracking) {
    FaultSpec f = fault(FaultType::kDetectionDropout, 1.0, 4.0);
    f.probability = 0.6;
    const MissionResult r = fly(scenario_with(f, 6.0));
    expect_safe_flight(r, 6.0);
    // About 60 % of the window's detections were lost, and the tracker never gave up.
    EXPECT_EQ(entered(r, TrackerState::kHold), nullptr);
    EXPECT_EQ(entered(r, TrackerState::kEmergency), nullptr) << transitions_text(r);
    EXPECT_GT(r.faults.counted.detections_used, 20u);
    EXPECT_GT(r.tracking_rate, 0.8);
}

TEST(FaultMission, DetectionOutliersAreRejectedAsOutliers) {
    FaultSpec f = fault(FaultType::kDetectionOutliers, 1.0, 4.0);
    f.rate = 0.3;
    f.distance_m = 5.0;
    const MissionResult r = fly(scenario_with(f, 6.0));
    expect_safe_flight(r, 6.0);
    const std::uint64_t moved = r.faults.faults[0].acted;
    EXPECT_GT(moved, 10u);
    // Most wrong detections are caught by the predictor's gate (a few fall inside it when the
    // random direction points near the target's own path, or while the fit restarts).
    EXPECT_GE(rejects(r, "predictor.outlier"), moved / 2);
    EXPECT_LE(rejects(r, "predictor.outlier"), moved);
    EXPECT_EQ(entered(r, TrackerState::kHold), nullptr);
    EXPECT_GT(r.tracking_rate, 0.8);
}

TEST(FaultMission, HiddenTargetRelocatesThenHoldsThenTracksAgain) {
    Params params = board_params();
    params.tracker_hold_timeout_s = 1.5;  // HOLD within a short mission
    const MissionResult r =
        fly(scenario_with(fault(FaultType::kTargetHidden, 1.0, 3.0), 8.0), params);
    expect_safe_flight(r, 8.0);
    const FaultTransition* relocating = entered(r, TrackerState::kRelocating, 1.0);
    ASSERT_NE(relocating, nullptr);
    EXPECT_EQ(relocating->reason, TransitionReason::kTargetLost);
    EXPECT_LT(relocating->t, 1.0 + params.tracker_relocate_timeout_s + 0.1);
    // HOLD when the loss has lasted the hold timeout, or sooner when a brake on the way to where
    // the target was seen (EMERGENCY: unseen space near that spot, hidden behind the person's
    // mask) stops the vehicle with the target still lost.
    const FaultTransition* hold = entered(r, TrackerState::kHold, relocating->t);
    ASSERT_NE(hold, nullptr) << transitions_text(r);
    if (hold->reason == TransitionReason::kTargetLostLong) {
        EXPECT_NEAR(hold->t, 1.0 + params.tracker_hold_timeout_s, 0.1);
    } else {
        EXPECT_EQ(hold->reason, TransitionReason::kStopped) << transitions_text(r);
        EXPECT_EQ(hold->from, TrackerState::kEmergency);
        EXPECT_LT(hold->t, 1.0 + params.tracker_hold_timeout_s + 0.1);
    }
    const FaultTransition* again = entered(r, TrackerState::kTracking, hold->t);
    ASSERT_NE(again, nullptr) << "never tracked again after the window";
    EXPECT_EQ(again->reason, TransitionReason::kTargetSeen);
    EXPECT_GE(again->t, 4.0);  // not before the target shows again
}

TEST(FaultMission, MissingDepthFramesNeverReachTheMap) {
    const Scenario s = scenario_with(fault(FaultType::kDepthMissing, 1.0, 2.0), 5.0);
    const MissionResult r = fly(s);
    expect_safe_flight(r, 5.0);
    // 30 Hz for 2 s; the map got exactly the others.
    EXPECT_NEAR(static_cast<double>(r.faults.faults[0].acted), 60.0, 2.0);
    Scenario clean = s;
    clean.faults.clear();
    const MissionResult baseline = fly(clean);
    EXPECT_TRUE(baseline.faults.faults.empty());
    EXPECT_EQ(r.faults.counted.depth_frames + r.faults.faults[0].acted, baseline.depth_frames);
    // Kestrel flies on with the map it has. The committed trajectory may be cut by unseen
    // space coming within the near-unknown radius as the vehicle moves during the gap, or by
    // obstacles seen for the first time when frames return: then the safety net brakes
    // (EMERGENCY) and the tracker plans again.
    const FaultTransition* emergency = entered(r, TrackerState::kEmergency);
    if (emergency != nullptr) {
        EXPECT_EQ(emergency->reason, TransitionReason::kCollisionAhead) << transitions_text(r);
        EXPECT_NE(entered(r, TrackerState::kTracking, emergency->t), nullptr);
    }
}

TEST(FaultMission, NanDepthReadingsAreRejectedAndCounted) {
    FaultSpec f = fault(FaultType::kDepthNan, 1.0, 2.0);
    f.share = 0.5;
    const Scenario s = scenario_with(f, 5.0);
    const MissionResult r = fly(s);
    expect_safe_flight(r, 5.0);
    Scenario clean = s;
    clean.faults.clear();
    const MissionResult baseline = fly(clean);
    const std::uint64_t invalidated = r.faults.faults[0].readings_invalidated;
    EXPECT_GT(invalidated, 100000u);
    // Every invalidated reading was counted invalid by the map (the frames still arrived).
    const auto invalid = [](const MissionResult& m) {
        return FaultCounted::get(m.faults.counted.map_rejects, "reading_invalid");
    };
    EXPECT_EQ(r.faults.counted.depth_frames, baseline.depth_frames);
    EXPECT_GE(invalid(r), invalidated);
    EXPECT_NEAR(static_cast<double>(invalid(r) - invalidated),
                static_cast<double>(
                    FaultCounted::get(baseline.faults.counted.map_rejects, "reading_invalid")),
                0.05 * static_cast<double>(invalidated));
}

TEST(FaultMission, ShortHeartbeatLossHoldsThenHandsOverToThePilot) {
    const MissionResult r = fly(scenario_with(fault(FaultType::kHeartbeatLoss, 1.0, 2.0), 5.0));
    expect_safe_flight(r, 5.0);
    EXPECT_EQ(r.faults.counted.link_losses, 1u);
    EXPECT_GT(r.faults.counted.link_frames_dropped, 100u);  // 100 Hz state, 1 Hz heartbeat
    const FaultTransition* hold = entered(r, TrackerState::kHold, 1.0);
    ASSERT_NE(hold, nullptr);
    EXPECT_EQ(hold->reason, TransitionReason::kLinkLost);
    EXPECT_LT(hold->t, 1.0 + 0.7);  // the link health's 0.5 s state timeout
    // Current behaviour (docs/faults.md): the autopilot's offboard-loss hold, seen when the
    // link returns, is taken for a pilot override, and Kestrel stops commanding.
    const FaultTransition* pilot = entered(r, TrackerState::kPilotControl, hold->t);
    ASSERT_NE(pilot, nullptr);
    EXPECT_EQ(pilot->reason, TransitionReason::kPilotOverride);
    EXPECT_GE(pilot->t, 3.0);
    EXPECT_EQ(entered(r, TrackerState::kLand), nullptr);
}

TEST(FaultMission, LongHeartbeatLossLands) {
    Params params = board_params();
    params.tracker_link_loss_land_s = 1.0;
    const MissionResult r =
        fly(scenario_with(fault(FaultType::kHeartbeatLoss, 1.0, 2.5), 5.0), params);
    EXPECT_TRUE(r.takeoff_completed);
    EXPECT_EQ(r.faults.counted.link_losses, 1u);
    const FaultTransition* hold = entered(r, TrackerState::kHold, 1.0);
    ASSERT_NE(hold, nullptr);
    EXPECT_EQ(hold->reason, TransitionReason::kLinkLost);
    const FaultTransition* land = entered(r, TrackerState::kLand, hold->t);
    ASSERT_NE(land, nullptr);
    EXPECT_EQ(land->reason, TransitionReason::kLinkLost);
    EXPECT_NEAR(land->t - hold->t, params.tracker_link_loss_land_s, 0.1);
    // Nothing is hit on the way down (the touchdown itself is floor contact, not checked here;
    // the mission ends before it).
    EXPECT_EQ(r.collisions, 0);
}

TEST(FaultMission, OdometryJumpIsReanchoredWithoutASetpointJump) {
    FaultSpec f = fault(FaultType::kOdometryJump, 2.0, 0.0);
    f.offset = Eigen::Vector3d(1.5, -1.0, 0.2);
    const MissionResult r = fly(scenario_with(f, 5.0));
    expect_safe_flight(r, 5.0);
    EXPECT_EQ(r.faults.faults[0].acted, 1u);
    EXPECT_EQ(r.faults.counted.estimator_resets, 1u);
    // A setpoint that jumped by 1.8 m would have the vehicle dash: its true speed stays a
    // walking follower's.
    EXPECT_LT(r.faults.max_speed_mps, 2.5);
    // No emergency because of the jump (the same mission without it has one ordinary
    // collision-ahead brake for a newly seen obstacle near 4 s).
    const FaultTransition* emergency = entered(r, TrackerState::kEmergency, f.start_s);
    EXPECT_TRUE(emergency == nullptr || emergency->t > f.start_s + 1.0) << transitions_text(r);
    EXPECT_EQ(entered(r, TrackerState::kHold), nullptr);
    EXPECT_GT(r.tracking_rate, 0.8);
}

TEST(FaultMission, PlannerFailureIsCountedAndFlownSafely) {
    const MissionResult r = fly(scenario_with(fault(FaultType::kPlannerFailure, 1.0, 2.0), 5.0));
    expect_safe_flight(r, 5.0);
    // Every planning cycle in the window failed (the plan task's 20 Hz, give or take a cycle).
    EXPECT_NEAR(static_cast<double>(r.faults.counted.plans_failed_injected), 40.0, 2.0);
    EXPECT_GE(r.faults.counted.plans_failed, r.faults.counted.plans_failed_injected);
    // No plan does not change the state: the committed trajectory is flown on and a brake is
    // stitched in before it ends.
    EXPECT_GT(r.faults.counted.brakes, 0u);
    for (const FaultTransition& t : r.faults.transitions) {
        EXPECT_FALSE(t.t > 1.0 && t.t < 3.0)
            << "transition to " << to_string(t.to) << " at " << t.t;
    }
    // After the window the tracker plans again: it leaves the window TRACKING, and commits
    // more plans than the 19 cycles before the window could. (An ordinary collision-ahead brake
    // may follow later, for an obstacle newly seen.)
    EXPECT_GT(r.plans_committed, 30u) << r.plans_committed;
    TrackerState at_window_end = TrackerState::kIdle;
    for (const FaultTransition& t : r.faults.transitions) {
        if (t.t <= 3.0) at_window_end = t.to;
    }
    EXPECT_EQ(at_window_end, TrackerState::kTracking) << transitions_text(r);
}

TEST(FaultMission, FaultsAreReproducibleAndReported) {
    Scenario s = scenario_with(fault(FaultType::kDetectionOutliers, 1.0, 2.0), 4.0);
    s.faults[0].rate = 0.5;
    s.faults[0].distance_m = 4.0;
    FaultSpec dropout = fault(FaultType::kDetectionDropout, 1.5, 1.0);
    dropout.probability = 0.5;
    FaultSpec nan = fault(FaultType::kDepthNan, 1.0, 1.0);
    nan.share = 0.2;
    s.faults.push_back(dropout);
    s.faults.push_back(nan);
    nlohmann::json a = mission_report_json(fly(s));
    nlohmann::json b = mission_report_json(fly(s));
    a.erase("timing");
    b.erase("timing");
    EXPECT_EQ(a.dump(), b.dump());
    ASSERT_TRUE(a.contains("faults"));
    EXPECT_EQ(a["faults"]["injected"].size(), 3u);
    EXPECT_EQ(a["faults"]["injected"][0]["type"], "detection_outliers");
    EXPECT_GT(a["faults"]["injected"][0]["acted"].get<int>(), 0);
    EXPECT_GT(a["faults"]["kestrel"]["detection_rejects"]["predictor.outlier"].get<int>(), 0);
    EXPECT_GT(a["faults"]["injected"][2]["readings_invalidated"].get<int>(), 0);
    // A scenario without faults has no `faults` object (its report is as before).
    s.faults.clear();
    EXPECT_FALSE(mission_report_json(fly(s)).contains("faults"));
}

}  // namespace
}  // namespace kestrel::sim
