// What a simulated (or replayed) mission leaves behind for its report: the world, the paths of
// the target and the vehicle with the tracker state, the distance between them, and the per-cycle
// planning times. Filled by the mission runner, read by the report writers.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "platform_linux/sim/world.hpp"

namespace kestrel::sim {

struct TraceSample {
    double t = 0.0;
    Eigen::Vector3d target = Eigen::Vector3d::Zero();
    Eigen::Vector3d vehicle = Eigen::Vector3d::Zero();
    int state = 0;                     // tracker::TrackerState as an integer
    double horizontal_distance = 0.0;  // vehicle to target, m
    bool target_visible = false;
    double clearance = 0.0;  // vehicle body to the nearest obstacle surface, m
    double yaw = 0.0;        // vehicle heading, ENU rad
};

struct PlanTiming {
    double t = 0.0;
    double predict_ms = 0.0;
    double front_ms = 0.0;
    double back_ms = 0.0;
    double total_ms = 0.0;
};

struct MissionTrace {
    std::string name;
    std::vector<Obstacle> obstacles;
    Eigen::Vector3d bounds_min = Eigen::Vector3d::Zero();
    Eigen::Vector3d bounds_max = Eigen::Vector3d::Zero();
    std::vector<std::string> state_names;  // index = state integer
    std::vector<TraceSample> samples;      // at a fixed rate (10 Hz)
    std::vector<PlanTiming> plans;         // one per planning cycle that planned
    double tracking_distance_m = 3.0;      // the r_t threshold, drawn on the distance plot

    // The name of a sample's state; "state N" for a number the trace has no name for.
    std::string state_name(int state) const {
        if (state >= 0 && static_cast<std::size_t>(state) < state_names.size())
            return state_names[static_cast<std::size_t>(state)];
        return "state " + std::to_string(state);
    }
};

}  // namespace kestrel::sim
