#pragma once

// RollingMap, part 2 of 4: the queries of search, corridor and safety checks. Included at the
// end of rolling_map.hpp; do not include directly.
//
// "Free" at voxel level: a vehicle centred anywhere in a cell is free when no occupied voxel
// centre lies within the inflation radius of that cell's centre, the cell is not cut by the
// ground/ceiling planes (with the radius), and the unknown policy allows it.

#include <algorithm>
#include <cmath>
#include <limits>

#include "map/rolling_map.hpp"

namespace kestrel::map {

namespace rolling_map_detail {

// One distance expression for point and box queries, so both agree to the last bit.
inline double squared_distance(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    const double dx = a.x() - b.x();
    const double dy = a.y() - b.y();
    const double dz = a.z() - b.z();
    return (dx * dx + dy * dy) + dz * dz;
}

}  // namespace rolling_map_detail

template <std::size_t N, std::size_t Z, std::size_t R>
Eigen::AlignedBox3d RollingMap<N, Z, R>::bounds() const {
    const double res = grid_.resolution();
    const auto n = static_cast<double>(N);
    const Eigen::Vector3d lo(origin_x_ * res, origin_y_ * res, grid_.z_origin());
    const Eigen::Vector3d hi((origin_x_ + n) * res, (origin_y_ + n) * res,
                             grid_.z_origin() + levels_ * res);
    return Eigen::AlignedBox3d(lo, hi);
}

// An unknown voxel may hide a surface, so near the vehicle it blocks as an occupied voxel does:
// every cell within the inflation radius of it (the near-unknown layer).
template <std::size_t N, std::size_t Z, std::size_t R>
bool RollingMap<N, Z, R>::unknown_blocks(const CellIndex& c) const {
    if (config_.unknown_policy == UnknownPolicy::kFree) return false;
    if (config_.unknown_policy == UnknownPolicy::kOccupied)
        return ((unknown_bits_[column_index(c.x, c.y)] >> c.z) & 1u) != 0;
    refresh_unknown_layer();
    return ((near_unknown_bits_[column_index(c.x, c.y)] >> c.z) & 1u) != 0;
}

template <std::size_t N, std::size_t Z, std::size_t R>
typename RollingMap<N, Z, R>::ColumnBits RollingMap<N, Z, R>::target_levels(std::int32_t x,
                                                                            std::int32_t y) const {
    if (!target_box_valid_ || x < target_lo_.x || x > target_hi_.x || y < target_lo_.y ||
        y > target_hi_.y)
        return 0;
    return level_range(target_lo_.z, target_hi_.z);
}

template <std::size_t N, std::size_t Z, std::size_t R>
VoxelState RollingMap<N, Z, R>::cell_state(const CellIndex& c) const {
    if (!initialized_ || !in_window(c)) return VoxelState::kOutside;
    const std::int8_t value = voxels_[voxel_index(c)].log_odds;
    if (value == LogOddsTable::kUnknown) return VoxelState::kUnknown;
    return table_.is_occupied(value) ? VoxelState::kOccupied : VoxelState::kFree;
}

template <std::size_t N, std::size_t Z, std::size_t R>
VoxelState RollingMap<N, Z, R>::voxel_state(const Eigen::Vector3d& p) const {
    if (!initialized_ || !is_sane_point(p)) return VoxelState::kOutside;
    return cell_state(grid_.cell_of(p));
}

template <std::size_t N, std::size_t Z, std::size_t R>
bool RollingMap<N, Z, R>::is_inflated_occupied(const Eigen::Vector3d& p) const {
    if (!initialized_ || !is_sane_point(p)) return false;
    return cell_inflated(grid_.cell_of(p));
}

template <std::size_t N, std::size_t Z, std::size_t R>
bool RollingMap<N, Z, R>::is_free(const Eigen::Vector3d& p) const {
    if (!initialized_ || !is_sane_point(p)) return false;
    const CellIndex c = grid_.cell_of(p);
    if (!in_window(c)) return false;
    const ColumnBits blocked = inflated_bits_[column_index(c.x, c.y)] | plane_bits_;
    if (((blocked >> c.z) & 1u) != 0) return false;
    return !unknown_blocks(c);
}

template <std::size_t N, std::size_t Z, std::size_t R>
bool RollingMap<N, Z, R>::is_box_free(const Eigen::AlignedBox3d& box) const {
    if (!initialized_ || box.isEmpty() || !is_sane_point(box.min()) || !is_sane_point(box.max()))
        return false;
    const CellIndex lo = grid_.cell_of(box.min());
    const CellIndex hi = grid_.cell_of(box.max());
    if (!in_window(lo) || !in_window(hi)) return false;
    const ColumnBits levels = level_range(lo.z, hi.z);
    if ((plane_bits_ & levels) != 0) return false;
    const bool all_unknown = config_.unknown_policy == UnknownPolicy::kOccupied;
    const bool near_unknown = config_.unknown_policy == UnknownPolicy::kOccupiedNearVehicle;
    if (near_unknown) refresh_unknown_layer();
    for (std::int32_t y = lo.y; y <= hi.y; ++y) {
        const std::size_t row = (static_cast<std::uint32_t>(y) & (N - 1)) * N;
        ColumnBits any = 0;
        for (std::int32_t x = lo.x; x <= hi.x; ++x) {
            const std::size_t column = row + (static_cast<std::uint32_t>(x) & (N - 1));
            any |= inflated_bits_[column];
            if (all_unknown) any |= unknown_bits_[column];
            if (near_unknown) any |= near_unknown_bits_[column];
        }
        if ((any & levels) != 0) return false;
    }
    return true;
}

template <std::size_t N, std::size_t Z, std::size_t R>
bool RollingMap<N, Z, R>::is_segment_free(const Eigen::Vector3d& a,
                                          const Eigen::Vector3d& b) const {
    if (!initialized_ || !is_sane_point(a) || !is_sane_point(b)) return false;
    bool free = true;
    traverse_segment(grid_, a, b, [&](const CellIndex& c) {
        const bool ok =
            in_window(c) &&
            (((inflated_bits_[column_index(c.x, c.y)] | plane_bits_) >> c.z) & 1u) == 0 &&
            !unknown_blocks(c);
        free = free && ok;
        return ok;
    });
    return free;
}

template <std::size_t N, std::size_t Z, std::size_t R>
double RollingMap<N, Z, R>::nearest_occupied_distance(const Eigen::Vector3d& p,
                                                      double max_radius) const {
    constexpr double kNone = std::numeric_limits<double>::infinity();
    if (!initialized_ || !is_sane_point(p) || !std::isfinite(max_radius) || max_radius < 0.0)
        return kNone;
    const double res = grid_.resolution();
    const auto reach = static_cast<std::int32_t>(std::fmin(10.0, std::ceil(max_radius / res)));
    const CellIndex c = grid_.cell_of(p);
    if (!in_window(c)) return kNone;
    double best_squared = max_radius * max_radius;
    bool found = false;
    for (std::int32_t y = c.y - reach; y <= c.y + reach; ++y)
        for (std::int32_t x = c.x - reach; x <= c.x + reach; ++x)
            for (std::int32_t z = c.z - reach; z <= c.z + reach; ++z) {
                const CellIndex q{x, y, z};
                if (!in_window(q) || !table_.is_occupied(voxels_[voxel_index(q)].log_odds))
                    continue;
                const double d = rolling_map_detail::squared_distance(grid_.center_of(q), p);
                if (d <= best_squared) {
                    best_squared = d;
                    found = true;
                }
            }
    return found ? std::sqrt(best_squared) : kNone;
}

}  // namespace kestrel::map
