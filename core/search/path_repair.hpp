// Repair of a predicted target path (paper Sect. III-B): discretize it at the map resolution
// and, where it passes through obstacles, bridge the free parts with grid A*.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "base/static_vector.hpp"
#include "corridor/path_curve.hpp"
#include "map/occupancy_query.hpp"
#include "search/grid_types.hpp"

namespace kestrel::search {

enum class RepairStatus : std::uint8_t {
    kClear,         // the whole path was free; `out` is its discretization
    kRepaired,      // occupied stretches were bridged (or trimmed at the ends)
    kPartial,       // a bridge failed or `out` filled up; `out` ends before the failure
    kNoFreeSample,  // no sample of the path is free
    kInvalidInput,
};

const char* to_string(RepairStatus status);

struct RepairCounters {
    std::uint32_t samples = 0;
    std::uint32_t occupied_samples = 0;
    std::uint32_t bridges = 0;
    std::uint32_t grid_expansions = 0;
    bool trimmed_head = false;  // the path began inside an obstacle
    bool trimmed_tail = false;  // the path ended inside an obstacle
};

// `scratch` holds one grid A* answer at a time (its capacity bounds a bridge's length). All
// bridges together expand at most `expansion_budget` cells (what a re-location's grid search
// left of its budget): a bridge the rest of it cannot finish ends the repair (kPartial).
RepairStatus repair_path(const map::OccupancyQuery& map, const corridor::PathCurve& predicted,
                         GridPathPlanner& planner, IVector<Eigen::Vector3d>& scratch,
                         IVector<Eigen::Vector3d>& out, RepairCounters& counters,
                         std::uint32_t expansion_budget = kNoExpansionLimit);

}  // namespace kestrel::search
