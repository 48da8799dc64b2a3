// The capacity-independent parts of the kinodynamic search: the input table, the moving goal,
// the heuristic, the analytic expansion and the visited-state key. KinodynamicSearch<N, M>
// (kinodynamic_search.hpp) owns the pools and runs the loop on top of these.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>

#include "base/static_vector.hpp"
#include "map/occupancy_query.hpp"
#include "search/search_config.hpp"
#include "search/search_types.hpp"

namespace kestrel::search::detail {

// (2 n_a + 1)^3 inputs at most, n_a <= 4.
inline constexpr std::size_t kMaxInputs = 9 * 9 * 9;
// Goal states for tau = 0, tick, 2 tick, ... deep enough for every node (see validate()).
inline constexpr std::size_t kMaxTicks = kMaxPathSegments + 1;

struct KinoNode {
    Eigen::Vector3d position;
    Eigen::Vector3d velocity;
    double g;  // cost from the start
    double h;  // heuristic at the node's own moving goal
    std::uint32_t parent;
    std::uint16_t ticks;  // time of the node in units of tick_s()
    std::uint16_t input;  // index into the input table of the primitive that reached it
    std::uint8_t steps;   // that primitive's duration in ticks
    std::uint8_t depth;   // primitives from the start
    bool closed;
};

struct OpenEntry {
    double f;
    std::uint32_t node;
};

// Lower f first; equal f goes to the older node, so ties never depend on heap layout.
struct OpenLess {
    bool operator()(const OpenEntry& a, const OpenEntry& b) const {
        return a.f < b.f || (a.f == b.f && a.node < b.node);
    }
};

inline constexpr std::uint32_t kNoParent = UINT32_MAX;

// Power-of-two slot count whose 3/4 load holds `nodes` entries.
constexpr std::size_t hash_slots_for(std::size_t nodes) {
    std::size_t slots = 4;
    while (slots - slots / 4 < nodes) slots *= 2;
    return slots;
}

// Everything one plan() call needs besides the pools.
class SearchCore {
  public:
    Status configure(const SearchConfig& config);
    const SearchConfig& config() const { return config_; }

    // Fills the goal table for this call; false when the target future is not finite.
    bool begin(const map::OccupancyQuery& map, const TargetFuture& target);
    double check_step() const { return check_step_; }
    double tick() const { return tick_; }
    std::size_t input_count() const { return inputs_.size(); }
    const Eigen::Vector3d& input(std::size_t i) const { return inputs_[i]; }
    double input_cost(std::size_t i) const { return input_costs_[i]; }
    const KinoState& goal(std::size_t ticks) const { return goals_[ticks]; }
    bool at_horizon(std::size_t ticks) const { return ticks >= horizon_ticks_; }

    double heuristic(const Eigen::Vector3d& p, const Eigen::Vector3d& v, std::size_t ticks) const;
    std::uint64_t voxel_key(const Eigen::Vector3d& p, const Eigen::Vector3d& v) const;
    // The one-shot OBVP trajectory from (p, v) to the node's goal, if feasible and free.
    bool try_analytic(const map::OccupancyQuery& map, const Eigen::Vector3d& p,
                      const Eigen::Vector3d& v, std::size_t ticks, Segment& out,
                      SearchCounters& counters) const;

  private:
    SearchConfig config_;
    StaticVector<Eigen::Vector3d, kMaxInputs> inputs_;
    StaticVector<double, kMaxInputs> input_costs_;  // |u|^2 + rho
    StaticVector<KinoState, kMaxTicks> goals_;
    double tick_ = 0.0;
    double check_step_ = 0.0;
    std::size_t horizon_ticks_ = 0;
};

// Builds result.path / end_state from node `last` back to the start; appends `analytic` when
// given. Nodes come as an IVector so one copy serves every pool size.
void build_path(const SearchCore& core, const IVector<KinoNode>& nodes, std::uint32_t last,
                const Segment* analytic, SearchResult& result);

}  // namespace kestrel::search::detail
