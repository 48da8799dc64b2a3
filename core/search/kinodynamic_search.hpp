// Target-informed kinodynamic hybrid A* (paper Sect. IV-A, Alg. 1) with bounded memory and work.
//
// State (p, v); primitives apply a constant input u from the table (2 n_a + 1 levels per axis
// of +-a_mt, inside |u| <= a_max) for k * dT_m / n_t seconds. Edge cost (|u|^2 + rho) dT;
// f = g + lambda D(x, x_g(tau)) + K_t max(0, S_t - tau), where D is the OBVP cost and the goal
// x_g(tau) = (1 - phi) x_tc + phi x_tp(tau) moves along the target's future with the node's time.
//
// A popped node ends the search when (in this order)
//   1. it is within goal_radius_m of its goal (not the start)  -> kReachedGoal
//   2. its time reaches the horizon S_t                        -> kReachedHorizon
//   3. the analytic OBVP trajectory to its goal is feasible   -> kReachedGoal (path ends at x_g)
// otherwise it is expanded, unless the expansion budget is spent (kBudgetExhausted). A full node
// pool or open list gives kPoolExhausted. Partial answers end at the node with the least
// heuristic seen so far (nearest the moving goal, deepest in time); every segment of every
// answer is collision-checked (free cubes of half a check step around samples a check step
// apart, which cover the segment: see segment_is_free) and within |v| <= v_max, |u| <= a_max.
// The one uncovered stretch is the first half step next to the start when the start itself is
// nearer than that to an obstacle (the vehicle is already there).
//
// Memory is the object's: NodeCapacity nodes, OpenCapacity heap entries, a visited hash keyed
// on the position voxel (optionally a velocity bin). Nothing is allocated while planning.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "base/bounded_heap.hpp"
#include "base/fixed_hash_map.hpp"
#include "base/static_vector.hpp"
#include "search/kinodynamic_core.hpp"
#include "search/segment_check.hpp"

namespace kestrel::search {

template <std::size_t NodeCapacity, std::size_t OpenCapacity>
class KinodynamicSearch {
    static_assert(NodeCapacity >= 2 && NodeCapacity < UINT32_MAX, "node capacity out of range");

  public:
    static constexpr std::size_t node_capacity() { return NodeCapacity; }
    static constexpr std::size_t open_capacity() { return OpenCapacity; }

    // kInvalidArgument (and the previous configuration kept) when the config is invalid.
    Status configure(const SearchConfig& config) {
        const Status s = core_.configure(config);
        configured_ = configured_ || s == Status::kOk;
        return s;
    }
    const SearchConfig& config() const { return core_.config(); }

    // Plans from `start` towards the target's future. Fills `result` completely every call.
    // `expansion_limit` lowers the configured expansion budget for this call (the searches of
    // one planning cycle share one budget).
    SearchStatus plan(const map::OccupancyQuery& map, const KinoState& start,
                      const TargetFuture& target, SearchResult& result,
                      std::uint32_t expansion_limit = kNoExpansionLimit);

  private:
    SearchStatus finish(SearchStatus status, std::uint32_t node, const Segment* analytic,
                        SearchResult& result) {
        detail::build_path(core_, nodes_, node, analytic, result);
        result.status = status;
        result.counters.nodes_used = static_cast<std::uint32_t>(nodes_.size());
        return status;
    }
    // Returns false when a pool is full.
    bool expand(const map::OccupancyQuery& map, std::uint32_t index, SearchResult& result);

    detail::SearchCore core_;
    bool configured_ = false;
    StaticVector<detail::KinoNode, NodeCapacity> nodes_;
    BoundedHeap<detail::OpenEntry, OpenCapacity, detail::OpenLess> open_;
    FixedHashMap<std::uint64_t, std::uint32_t, detail::hash_slots_for(NodeCapacity)> visited_;
    std::uint32_t best_ = 0;
    double best_h_ = 0.0;
};

template <std::size_t N, std::size_t M>
SearchStatus KinodynamicSearch<N, M>::plan(const map::OccupancyQuery& map, const KinoState& start,
                                           const TargetFuture& target, SearchResult& result,
                                           std::uint32_t expansion_limit) {
    result.path.clear();
    result.path.origin = start.position;
    result.counters = SearchCounters{};
    result.has_escape_point = false;
    result.end_state = start;
    nodes_.clear();
    open_.clear();
    visited_.clear();
    if (!configured_ && core_.configure(SearchConfig{}) == Status::kOk) configured_ = true;
    if (!start.position.allFinite() || !start.velocity.allFinite() || !core_.begin(map, target)) {
        result.status = SearchStatus::kInvalidInput;
        return result.status;
    }
    ++result.counters.collision_checks;
    if (!map.is_free(start.position)) {
        result.has_escape_point =
            nearest_free_point(map, start.position, map.resolution(),
                               core_.config().escape_radius_m, result.escape_point);
        result.status = SearchStatus::kStartOccupied;
        return result.status;
    }
    detail::KinoNode root{};
    root.position = start.position;
    root.velocity = start.velocity;
    root.h = core_.heuristic(start.position, start.velocity, 0);
    root.parent = detail::kNoParent;
    (void)nodes_.push_back(root);
    (void)visited_.insert(core_.voxel_key(start.position, start.velocity), 0);
    (void)open_.push({root.h, 0});
    best_ = 0;
    best_h_ = root.h;
    const auto configured = static_cast<std::uint32_t>(core_.config().max_expansions);
    const std::uint32_t budget = expansion_limit < configured ? expansion_limit : configured;
    const double goal_radius2 = core_.config().goal_radius_m * core_.config().goal_radius_m;
    while (!open_.empty()) {
        const detail::OpenEntry entry = open_.pop();
        detail::KinoNode& node = nodes_[entry.node];
        if (node.closed || entry.f != node.g + node.h) continue;  // stale entry
        const KinoState& goal = core_.goal(node.ticks);
        // The start itself never "reaches" the goal: a complete answer has a segment at least.
        if (entry.node != 0 && (node.position - goal.position).squaredNorm() <= goal_radius2) {
            return finish(SearchStatus::kReachedGoal, entry.node, nullptr, result);
        }
        if (core_.at_horizon(node.ticks)) {
            return finish(SearchStatus::kReachedHorizon, entry.node, nullptr, result);
        }
        Segment analytic;
        if (core_.try_analytic(map, node.position, node.velocity, node.ticks, analytic,
                               result.counters)) {
            return finish(SearchStatus::kReachedGoal, entry.node, &analytic, result);
        }
        if (result.counters.expansions >= budget) {
            return finish(SearchStatus::kBudgetExhausted, best_, nullptr, result);
        }
        node.closed = true;
        ++result.counters.expansions;
        if (!expand(map, entry.node, result)) {
            return finish(SearchStatus::kPoolExhausted, best_, nullptr, result);
        }
        if (open_.size() > result.counters.open_high_water) {
            result.counters.open_high_water = static_cast<std::uint32_t>(open_.size());
        }
    }
    return finish(SearchStatus::kNoPath, best_, nullptr, result);
}

template <std::size_t N, std::size_t M>
bool KinodynamicSearch<N, M>::expand(const map::OccupancyQuery& map, std::uint32_t index,
                                     SearchResult& result) {
    const detail::KinoNode parent = nodes_[index];
    const SearchConfig& config = core_.config();
    const double v_max2 = config.max_speed * config.max_speed;
    const double parent_speed = parent.velocity.norm();
    for (int steps = 1; steps <= config.duration_steps; ++steps) {
        const double dt = core_.tick() * steps;
        const auto ticks = static_cast<std::size_t>(parent.ticks + steps);
        for (std::size_t i = 0; i < core_.input_count(); ++i) {
            ++result.counters.primitives;
            const Eigen::Vector3d& u = core_.input(i);
            const Eigen::Vector3d v1 = parent.velocity + u * dt;
            if (v1.squaredNorm() > v_max2) continue;
            const Eigen::Vector3d p1 = parent.position + parent.velocity * dt + u * (0.5 * dt * dt);
            const std::uint64_t key = core_.voxel_key(p1, v1);
            const double g1 = parent.g + core_.input_cost(i) * dt;
            std::uint32_t* existing = visited_.find(key);
            if (existing != nullptr) {
                const detail::KinoNode& other = nodes_[*existing];
                if (other.closed || g1 >= other.g) continue;
            } else if (nodes_.full()) {
                return false;
            }
            Segment primitive;
            primitive.p0 = parent.position;
            primitive.v0 = parent.velocity;
            primitive.a0 = u;
            primitive.duration = dt;
            const double speed = std::fmax(parent_speed, v1.norm());  // |v| is linear in t
            if (!segment_is_free(map, primitive, speed, core_.check_step(),
                                 result.counters.collision_checks)) {
                continue;
            }
            detail::KinoNode child{};
            child.position = p1;
            child.velocity = v1;
            child.g = g1;
            child.h = core_.heuristic(p1, v1, ticks);
            child.parent = index;
            child.ticks = static_cast<std::uint16_t>(ticks);
            child.input = static_cast<std::uint16_t>(i);
            child.steps = static_cast<std::uint8_t>(steps);
            child.depth = static_cast<std::uint8_t>(parent.depth + 1);
            std::uint32_t child_index = 0;
            if (existing != nullptr) {
                child_index = *existing;
                nodes_[child_index] = child;
            } else {
                child_index = static_cast<std::uint32_t>(nodes_.size());
                (void)nodes_.push_back(child);
                if (visited_.insert(key, child_index) == nullptr) return false;
            }
            if (!open_.push({child.g + child.h, child_index})) return false;
            if (child.h < best_h_) {
                best_h_ = child.h;
                best_ = child_index;
            }
        }
    }
    return true;
}

}  // namespace kestrel::search
