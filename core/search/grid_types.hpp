// Grid A* vocabulary (re-locating, paper Sect. III-B): status, counters, the capacity-erased
// planner interface the path repair uses, and the 26-neighbourhood with its exact heuristic.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "base/static_vector.hpp"
#include "map/occupancy_query.hpp"
#include "search/search_types.hpp"

namespace kestrel::search {

enum class GridStatus : std::uint8_t {
    kReached,          // optimal (shortest 26-connected) path to the goal cell
    kBudgetExhausted,  // partial: path to the expanded cell nearest the goal
    kPoolExhausted,    // partial: node pool, open list or output capacity full
    kNoPath,           // partial: every reachable cell expanded; path to the nearest one
    kStartOccupied,
    kGoalOccupied,  // no free cell within one step of the goal point
    kInvalidInput,
};

const char* to_string(GridStatus status);

struct GridCounters {
    std::uint32_t expansions = 0;
    std::uint32_t nodes_used = 0;
    std::uint32_t collision_checks = 0;
    double length_m = 0.0;  // length of the returned polyline
};

// Cells are the lattice from + resolution * (i, j, k): the start is a cell centre, so a free
// start point is a free cell. The path is `from`, the cells in between, the goal cell and, if
// it differs from it and is free, `to` itself (within 1.5 cell diagonals of the goal cell).
// `expansion_limit` lowers the configured expansion budget for one call (several searches
// sharing one budget); kNoExpansionLimit keeps it.
class GridPathPlanner {
  public:
    virtual GridStatus find_path(const map::OccupancyQuery& map, const Eigen::Vector3d& from,
                                 const Eigen::Vector3d& to, IVector<Eigen::Vector3d>& path,
                                 GridCounters& counters, std::uint32_t expansion_limit) = 0;
    GridStatus find_path(const map::OccupancyQuery& map, const Eigen::Vector3d& from,
                         const Eigen::Vector3d& to, IVector<Eigen::Vector3d>& path,
                         GridCounters& counters) {
        return find_path(map, from, to, path, counters, kNoExpansionLimit);
    }

  protected:
    ~GridPathPlanner() = default;
};

namespace grid {

// Octile distance in 3-D: exact shortest 26-connected length without obstacles, so the A*
// heuristic is admissible and consistent (no overweighting).
double octile_distance(int dx, int dy, int dz);
// Step cost of the 26 moves in cells: 1, sqrt(2), sqrt(3).
double step_length(int dx, int dy, int dz);
// Packs cell offsets (21 bits each, relative to the start) into a hash key.
std::uint64_t cell_key(int x, int y, int z);

}  // namespace grid
}  // namespace kestrel::search
