#include "search/path_repair.hpp"

#include <cmath>

namespace kestrel::search {

const char* to_string(RepairStatus status) {
    switch (status) {
        case RepairStatus::kClear:
            return "clear";
        case RepairStatus::kRepaired:
            return "repaired";
        case RepairStatus::kPartial:
            return "partial";
        case RepairStatus::kNoFreeSample:
            return "no_free_sample";
        case RepairStatus::kInvalidInput:
            return "invalid_input";
    }
    return "unknown";
}

RepairStatus repair_path(const map::OccupancyQuery& map, const corridor::PathCurve& predicted,
                         GridPathPlanner& planner, IVector<Eigen::Vector3d>& scratch,
                         IVector<Eigen::Vector3d>& out, RepairCounters& counters,
                         std::uint32_t expansion_budget) {
    counters = RepairCounters{};
    out.clear();
    const double duration = predicted.duration();
    const double speed = predicted.speed_bound();
    const double resolution = map.resolution();
    if (!std::isfinite(duration) || duration < 0.0 || !std::isfinite(speed) || speed < 0.0 ||
        !(resolution > 0.0)) {
        return RepairStatus::kInvalidInput;
    }
    const double count = std::ceil(duration * speed / resolution);
    if (count > 1.0e7) return RepairStatus::kInvalidInput;
    const int n = count < 1.0 ? 1 : static_cast<int>(count);
    bool have_free = false;
    bool in_gap = false;
    Eigen::Vector3d last_free = Eigen::Vector3d::Zero();
    for (int i = 0; i <= n; ++i) {
        const Eigen::Vector3d p = predicted.position(duration * i / n);
        if (!p.allFinite()) return RepairStatus::kInvalidInput;
        ++counters.samples;
        if (!map.is_free(p)) {
            ++counters.occupied_samples;
            if (!have_free) counters.trimmed_head = true;
            in_gap = true;
            continue;
        }
        if (in_gap && have_free) {
            const std::uint32_t left = expansion_budget - counters.grid_expansions;
            if (left == 0) return RepairStatus::kPartial;
            GridCounters grid;
            const GridStatus s = planner.find_path(map, last_free, p, scratch, grid, left);
            counters.grid_expansions += grid.expansions;
            if (s != GridStatus::kReached) return RepairStatus::kPartial;
            ++counters.bridges;
            // scratch[0] is last_free, already in `out`; the bridge ends at p.
            for (std::size_t k = 1; k < scratch.size(); ++k) {
                if (!out.push_back(scratch[k])) return RepairStatus::kPartial;
            }
        } else if (!out.push_back(p)) {
            return RepairStatus::kPartial;
        }
        in_gap = false;
        have_free = true;
        last_free = p;
    }
    if (!have_free) return RepairStatus::kNoFreeSample;
    counters.trimmed_tail = in_gap;
    return counters.occupied_samples == 0 ? RepairStatus::kClear : RepairStatus::kRepaired;
}

}  // namespace kestrel::search
