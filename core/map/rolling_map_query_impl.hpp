#pragma once

// RollingMap, part 2 of 3: the queries of search, corridor and safety checks. Included at the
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
// every cell within the inflation radius of it (the inflation kernel, by columns).
template <std::size_t N, std::size_t Z, std::size_t R>
bool RollingMap<N, Z, R>::unknown_blocks(const CellIndex& c) const {
    if (config_.unknown_policy == UnknownPolicy::kFree) return false;
    if (config_.unknown_policy == UnknownPolicy::kOccupied)
        return ((unknown_bits_[column_index(c.x, c.y)] >> c.z) & 1u) != 0;
    const double reach = near_radius_ + config_.unknown_inflation_radius;
    if (rolling_map_detail::squared_distance(grid_.center_of(c), vehicle_position_) >
        reach * reach * (1.0 + 1e-9) + 1e-12)
        return false;
    return near_unknown_reaches(c, c);
}

// Whether a near unknown voxel blocks a cell of the range lo..hi: one within the kernel of it
// (by columns: a column's offset (ex, ey) from the range picks the kernel's half height, which
// bounds the levels within the radius of the range), or, inside the last frame's target box,
// one in the range itself (masked voxels are not inflated). Masked voxels hide the person, not
// unseen obstacles, so they are near within the configured radius only, not the widened one.
template <std::size_t N, std::size_t Z, std::size_t R>
bool RollingMap<N, Z, R>::near_unknown_reaches(const CellIndex& lo, const CellIndex& hi) const {
    const std::int32_t reach = unknown_kernel_.reach();
    const bool all_near = within_near_radius(CellIndex{lo.x - reach, lo.y - reach, lo.z - reach},
                                             CellIndex{hi.x + reach, hi.y + reach, hi.z + reach});
    for (std::int32_t y = lo.y - reach; y <= hi.y + reach; ++y) {
        const std::int32_t ey = y < lo.y ? lo.y - y : (y > hi.y ? y - hi.y : 0);
        for (std::int32_t x = lo.x - reach; x <= hi.x + reach; ++x) {
            const std::int32_t ex = x < lo.x ? lo.x - x : (x > hi.x ? x - hi.x : 0);
            const int half = unknown_kernel_.half_height_at(ex, ey);
            if (half < 0 || !in_window(CellIndex{x, y, 0})) continue;
            ColumnBits candidates =
                unknown_bits_[column_index(x, y)] & level_range(lo.z - half, hi.z + half);
            if (candidates == 0) continue;
            const ColumnBits in_target = target_levels(x, y);
            ColumnBits masked = 0;
            if (in_target != 0) {
                const ColumnBits own = ex == 0 && ey == 0 ? level_range(lo.z, hi.z) : 0;
                masked = candidates & in_target & own;
                candidates &= static_cast<ColumnBits>(~in_target);
            }
            if (candidates != 0 && !all_near)
                candidates = near_only(x, y, candidates, near_radius_);
            if (candidates != 0) return true;
            if (masked != 0 && near_only(x, y, masked, config_.unknown_near_radius) != 0)
                return true;
        }
    }
    return false;
}

// Whether every voxel centre of the cell range lo..hi lies within the near radius of the vehicle
// (then the per-voxel distance test can be skipped): the farthest centre is at a corner.
template <std::size_t N, std::size_t Z, std::size_t R>
bool RollingMap<N, Z, R>::within_near_radius(const CellIndex& lo, const CellIndex& hi) const {
    const double r = near_radius_;
    const Eigen::Vector3d a = grid_.center_of(lo);
    const Eigen::Vector3d b = grid_.center_of(hi);
    const double dx =
        std::max(std::abs(a.x() - vehicle_position_.x()), std::abs(b.x() - vehicle_position_.x()));
    const double dy =
        std::max(std::abs(a.y() - vehicle_position_.y()), std::abs(b.y() - vehicle_position_.y()));
    const double dz =
        std::max(std::abs(a.z() - vehicle_position_.z()), std::abs(b.z() - vehicle_position_.z()));
    // A margin of a hundredth of a cell keeps rounding from ever counting a far voxel near.
    const double margin = 0.01 * grid_.resolution();
    const double reach = r - margin;
    return reach > 0.0 && (dx * dx + dy * dy) + dz * dz <= reach * reach;
}

template <std::size_t N, std::size_t Z, std::size_t R>
typename RollingMap<N, Z, R>::ColumnBits RollingMap<N, Z, R>::target_levels(std::int32_t x,
                                                                            std::int32_t y) const {
    if (!target_box_valid_ || x < target_lo_.x || x > target_hi_.x || y < target_lo_.y ||
        y > target_hi_.y)
        return 0;
    return level_range(target_lo_.z, target_hi_.z);
}

// The levels of `bits` in column (x, y) whose voxel centres lie within `radius` of the vehicle.
template <std::size_t N, std::size_t Z, std::size_t R>
typename RollingMap<N, Z, R>::ColumnBits RollingMap<N, Z, R>::near_only(std::int32_t x,
                                                                        std::int32_t y,
                                                                        ColumnBits bits,
                                                                        double radius) const {
    ColumnBits blocked = 0;
    while (bits != 0) {
        const auto z = static_cast<std::int32_t>(__builtin_ctzll(bits));
        bits &= static_cast<ColumnBits>(bits - 1);
        if (rolling_map_detail::squared_distance(grid_.center_of(CellIndex{x, y, z}),
                                                 vehicle_position_) <= radius * radius)
            blocked |= static_cast<ColumnBits>(ColumnBits{1} << z);
    }
    return blocked;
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
    for (std::int32_t y = lo.y; y <= hi.y; ++y) {
        const std::size_t row = (static_cast<std::uint32_t>(y) & (N - 1)) * N;
        ColumnBits any = 0;
        for (std::int32_t x = lo.x; x <= hi.x; ++x) {
            const std::size_t column = row + (static_cast<std::uint32_t>(x) & (N - 1));
            any |= inflated_bits_[column];
            if (all_unknown) any |= unknown_bits_[column];
        }
        if ((any & levels) != 0) return false;
    }
    if (config_.unknown_policy != UnknownPolicy::kOccupiedNearVehicle) return true;
    // Near-vehicle unknown voxels block every cell within the inflation radius: look for one
    // within that radius of the box's cell centres, skipping the search when even the widened
    // box is clearly beyond the near radius.
    const Eigen::AlignedBox3d centres(grid_.center_of(lo), grid_.center_of(hi));
    const double r = near_radius_;
    const double inflation = config_.unknown_inflation_radius;
    Eigen::AlignedBox3d widened = centres;
    widened.min().array() -= inflation;
    widened.max().array() += inflation;
    if (widened.squaredExteriorDistance(vehicle_position_) > r * r * (1.0 + 1e-9) + 1e-12)
        return true;
    return !near_unknown_reaches(lo, hi);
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
