// 26-connected grid A* with an admissible, consistent heuristic (octile distance), a bounded
// node pool and an expansion budget. Used to re-locate the target (paper Sect. III-B) and to
// repair predicted paths that pass through obstacles.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "base/bounded_heap.hpp"
#include "base/fixed_hash_map.hpp"
#include "base/static_vector.hpp"
#include "search/grid_types.hpp"
#include "search/kinodynamic_core.hpp"
#include "search/search_config.hpp"

namespace kestrel::search {

template <std::size_t NodeCapacity>
class GridAStar final : public GridPathPlanner {
    static_assert(NodeCapacity >= 2 && NodeCapacity < UINT32_MAX, "node capacity out of range");

  public:
    static constexpr std::size_t node_capacity() { return NodeCapacity; }

    Status configure(const GridSearchConfig& config) {
        if (config.validate() != Status::kOk) return Status::kInvalidArgument;
        config_ = config;
        return Status::kOk;
    }

    using GridPathPlanner::find_path;
    GridStatus find_path(const map::OccupancyQuery& map, const Eigen::Vector3d& from,
                         const Eigen::Vector3d& to, IVector<Eigen::Vector3d>& path,
                         GridCounters& counters, std::uint32_t expansion_limit) override;

  private:
    struct Node {
        std::int32_t x, y, z;
        double g, h;
        std::uint32_t parent;
        bool closed;
    };
    struct Entry {
        double f, g;
        std::uint32_t node;
    };
    // Lower f; then deeper (larger g), which finishes equal-f paths sooner; then older node.
    struct Less {
        bool operator()(const Entry& a, const Entry& b) const {
            if (a.f != b.f) return a.f < b.f;
            if (a.g != b.g) return a.g > b.g;
            return a.node < b.node;
        }
    };

    Eigen::Vector3d cell_point(int x, int y, int z) const {
        return from_ + resolution_ * Eigen::Vector3d(x, y, z);
    }
    GridStatus emit(GridStatus status, std::uint32_t last, const Eigen::Vector3d& to,
                    IVector<Eigen::Vector3d>& path, GridCounters& counters) const;

    GridSearchConfig config_;
    StaticVector<Node, NodeCapacity> nodes_;
    BoundedHeap<Entry, NodeCapacity, Less> open_;
    FixedHashMap<std::uint64_t, std::uint32_t, detail::hash_slots_for(NodeCapacity)> index_;
    Eigen::Vector3d from_ = Eigen::Vector3d::Zero();
    double resolution_ = 0.1;
    int goal_[3] = {0, 0, 0};
    bool append_goal_point_ = false;
};

template <std::size_t N>
GridStatus GridAStar<N>::find_path(const map::OccupancyQuery& map, const Eigen::Vector3d& from,
                                   const Eigen::Vector3d& to, IVector<Eigen::Vector3d>& path,
                                   GridCounters& counters, std::uint32_t expansion_limit) {
    counters = GridCounters{};
    path.clear();
    nodes_.clear();
    open_.clear();
    index_.clear();
    resolution_ = map.resolution();
    from_ = from;
    if (!from.allFinite() || !to.allFinite() || !(resolution_ > 0.0)) {
        return GridStatus::kInvalidInput;
    }
    const Eigen::Vector3d cells = (to - from) / resolution_;
    if (cells.cwiseAbs().maxCoeff() > 1.0e6) return GridStatus::kInvalidInput;
    ++counters.collision_checks;
    if (!map.is_free(from)) return GridStatus::kStartOccupied;
    // The goal cell: the nearest lattice cell to `to`, or its nearest free neighbour.
    const int gx = static_cast<int>(std::lround(cells.x()));
    const int gy = static_cast<int>(std::lround(cells.y()));
    const int gz = static_cast<int>(std::lround(cells.z()));
    double best_distance = -1.0;
    for (int dz = -1; dz <= 1; ++dz) {
        for (int dy = -1; dy <= 1; ++dy) {
            for (int dx = -1; dx <= 1; ++dx) {
                const Eigen::Vector3d q = cell_point(gx + dx, gy + dy, gz + dz);
                const double d = (q - to).squaredNorm();
                if (best_distance >= 0.0 && d >= best_distance) continue;
                ++counters.collision_checks;
                if (!map.is_free(q)) continue;
                best_distance = d;
                goal_[0] = gx + dx;
                goal_[1] = gy + dy;
                goal_[2] = gz + dz;
            }
        }
    }
    if (best_distance < 0.0) return GridStatus::kGoalOccupied;
    ++counters.collision_checks;
    append_goal_point_ = map.is_free(to);

    const double root_h = resolution_ * grid::octile_distance(goal_[0], goal_[1], goal_[2]);
    (void)nodes_.push_back(Node{0, 0, 0, 0.0, root_h, detail::kNoParent, false});
    (void)index_.insert(grid::cell_key(0, 0, 0), 0);
    (void)open_.push({root_h, 0.0, 0});
    std::uint32_t best = 0;
    const std::uint32_t configured = static_cast<std::uint32_t>(config_.max_expansions);
    const std::uint32_t budget = expansion_limit < configured ? expansion_limit : configured;
    while (!open_.empty()) {
        const Entry entry = open_.pop();
        Node& node = nodes_[entry.node];
        if (node.closed || entry.g != node.g) continue;  // stale
        if (node.x == goal_[0] && node.y == goal_[1] && node.z == goal_[2]) {
            return emit(GridStatus::kReached, entry.node, to, path, counters);
        }
        if (counters.expansions >= budget) {
            return emit(GridStatus::kBudgetExhausted, best, to, path, counters);
        }
        node.closed = true;
        ++counters.expansions;
        const Node current = node;
        for (int dz = -1; dz <= 1; ++dz) {
            for (int dy = -1; dy <= 1; ++dy) {
                for (int dx = -1; dx <= 1; ++dx) {
                    if (dx == 0 && dy == 0 && dz == 0) continue;
                    const int x = current.x + dx, y = current.y + dy, z = current.z + dz;
                    const std::uint64_t key = grid::cell_key(x, y, z);
                    const double g = current.g + resolution_ * grid::step_length(dx, dy, dz);
                    std::uint32_t* existing = index_.find(key);
                    if (existing != nullptr &&
                        (nodes_[*existing].closed || g >= nodes_[*existing].g)) {
                        continue;
                    }
                    if (existing == nullptr) {
                        ++counters.collision_checks;
                        if (!map.is_free(cell_point(x, y, z))) continue;
                        if (nodes_.full()) {
                            return emit(GridStatus::kPoolExhausted, best, to, path, counters);
                        }
                    }
                    const double h = resolution_ * grid::octile_distance(goal_[0] - x, goal_[1] - y,
                                                                         goal_[2] - z);
                    std::uint32_t i = 0;
                    if (existing != nullptr) {
                        i = *existing;
                        nodes_[i].g = g;
                        nodes_[i].parent = entry.node;
                    } else {
                        i = static_cast<std::uint32_t>(nodes_.size());
                        (void)nodes_.push_back(Node{x, y, z, g, h, entry.node, false});
                        (void)index_.insert(key, i);
                    }
                    if (!open_.push({g + h, g, i})) {
                        return emit(GridStatus::kPoolExhausted, best, to, path, counters);
                    }
                    if (h < nodes_[best].h) best = i;
                }
            }
        }
    }
    return emit(GridStatus::kNoPath, best, to, path, counters);
}

template <std::size_t N>
GridStatus GridAStar<N>::emit(GridStatus status, std::uint32_t last, const Eigen::Vector3d& to,
                              IVector<Eigen::Vector3d>& path, GridCounters& counters) const {
    counters.nodes_used = static_cast<std::uint32_t>(nodes_.size());
    std::size_t length = 0;
    for (std::uint32_t i = last; i != detail::kNoParent; i = nodes_[i].parent) ++length;
    const bool reached = status == GridStatus::kReached;
    const Eigen::Vector3d last_point = cell_point(nodes_[last].x, nodes_[last].y, nodes_[last].z);
    const bool append_to = reached && append_goal_point_ && (last_point - to).squaredNorm() > 0.0;
    const std::size_t total = length + (append_to ? 1 : 0);
    if (total > path.capacity()) status = GridStatus::kPoolExhausted;
    // Cells beyond the capacity are dropped from the goal end: the start is always kept.
    const std::size_t kept = total > path.capacity() ? path.capacity() : total;
    (void)path.resize(kept, Eigen::Vector3d::Zero());
    std::size_t slot = length;
    for (std::uint32_t i = last; i != detail::kNoParent; i = nodes_[i].parent) {
        --slot;
        if (slot < kept)
            path[slot] = slot == 0 ? from_ : cell_point(nodes_[i].x, nodes_[i].y, nodes_[i].z);
    }
    if (append_to && kept == total) path[kept - 1] = to;
    for (std::size_t k = 1; k < path.size(); ++k)
        counters.length_m += (path[k] - path[k - 1]).norm();
    return status;
}

}  // namespace kestrel::search
