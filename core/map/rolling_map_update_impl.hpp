#pragma once

// RollingMap, part 1 of 4: initialization, voxel writes, the incremental inflated layer and
// rolling. Included at the end of rolling_map.hpp; do not include directly.

#include <algorithm>
#include <cmath>

#include "map/rolling_map.hpp"

namespace kestrel::map {

template <std::size_t N, std::size_t Z, std::size_t R>
typename RollingMap<N, Z, R>::ColumnBits RollingMap<N, Z, R>::level_range(std::int32_t lo,
                                                                          std::int32_t hi) {
    if (lo < 0) lo = 0;
    if (hi > static_cast<std::int32_t>(Z) - 1) hi = static_cast<std::int32_t>(Z) - 1;
    if (hi < lo) return 0;
    const std::uint64_t upper = hi >= 63 ? ~std::uint64_t{0} : ((std::uint64_t{1} << (hi + 1)) - 1);
    const std::uint64_t lower = (std::uint64_t{1} << lo) - 1;
    return static_cast<ColumnBits>(upper & ~lower);
}

template <std::size_t N, std::size_t Z, std::size_t R>
Status RollingMap<N, Z, R>::init(const MapConfig& config, const Eigen::Vector3d& takeoff) {
    initialized_ = false;
    const Status valid = config.validate(Z, R);
    if (valid != Status::kOk) return valid;
    if (!is_sane_point(takeoff)) return Status::kInvalidArgument;
    config_ = config;
    near_radius_ = config.unknown_near_radius;
    table_ = LogOddsTable::from_config(config);
    ray_budget_ = config.max_rays_per_frame == 0 ? R : config.max_rays_per_frame;
    grid_ = GridGeometry(config.resolution, config.z_min);
    levels_ = static_cast<std::int32_t>(
        std::ceil((config.z_max - config.z_min) / config.resolution - 1e-6));
    levels_ = std::clamp(levels_, std::int32_t{1}, static_cast<std::int32_t>(Z));
    if (!kernel_.build(config.inflation_radius / config.resolution) ||
        !unknown_kernel_.build(config.unknown_inflation_radius / config.resolution)) {
        return Status::kInvalidArgument;
    }
    band_bits_ = level_range(0, levels_ - 1);
    plane_bits_ = 0;
    for (std::int32_t k = 0; k < levels_; ++k) {
        const double zc = config.z_min + (k + 0.5) * config.resolution;
        const bool below_ground = zc < config.ground_z + config.inflation_radius;
        const bool above_ceiling =
            config.ceiling_enabled && zc > config.ceiling_z - config.inflation_radius;
        if (below_ground || above_ceiling) plane_bits_ |= level_range(k, k);
    }
    clear_storage();
    unknown_layer_stats_ = UnknownLayerStats();
    merge_hit_.fill(0);
    merge_clear_.fill(0);
    ray_count_ = 0;
    frame_tag_ = 0;
    rejects_.reset();
    has_frame_ = false;
    last_stamp_ = Timestamp();
    const CellIndex c = grid_.cell_of(takeoff);
    origin_x_ = c.x - static_cast<std::int32_t>(N / 2);
    origin_y_ = c.y - static_cast<std::int32_t>(N / 2);
    vehicle_position_ = takeoff;
    initialized_ = true;
    mark_free_sphere(takeoff, config.free_bubble_radius);
    return Status::kOk;
}

template <std::size_t N, std::size_t Z, std::size_t R>
void RollingMap<N, Z, R>::clear_storage() {
    voxels_.fill(VoxelCell{});
    inflation_count_.fill(0);
    frame_tag_ = 0;
    inflated_bits_.fill(0);
    unknown_bits_.fill(band_bits_);
    target_box_valid_ = false;
    unknown_layer_stale_ = true;
}

template <std::size_t N, std::size_t Z, std::size_t R>
void RollingMap<N, Z, R>::set_voxel(const CellIndex& c, std::size_t v, std::int8_t value) {
    const std::int8_t old = voxels_[v].log_odds;
    if (old == value) return;
    if (old == LogOddsTable::kUnknown) {
        unknown_bits_[v / Z] &= static_cast<ColumnBits>(~(ColumnBits{1} << c.z));
        unknown_layer_stale_ = true;
    }
    voxels_[v].log_odds = value;
    const bool was_occupied = table_.is_occupied(old);
    const bool now_occupied = table_.is_occupied(value);
    if (was_occupied != now_occupied) apply_kernel(c, now_occupied ? 1 : -1, window_clip());
}

// By kernel columns: each is one contiguous run of counts along z, and its bit mask is written
// once (a frame that turns thousands of voxels occupied spends most of its time here).
template <std::size_t N, std::size_t Z, std::size_t R>
void RollingMap<N, Z, R>::apply_kernel(const CellIndex& c, int delta, const Clip& clip) {
    for (const KernelColumn* k = kernel_.columns_begin(); k != kernel_.columns_end(); ++k) {
        const std::int32_t x = c.x + k->dx;
        const std::int32_t y = c.y + k->dy;
        if (x < clip.x0 || x >= clip.x1 || y < clip.y0 || y >= clip.y1) continue;
        const std::int32_t z0 = std::max(c.z - k->half_height, 0);
        const std::int32_t z1 = std::min(c.z + k->half_height, levels_ - 1);
        const std::size_t column = column_index(x, y);
        std::uint16_t* counts = inflation_count_.data() + column * Z;
        if (delta > 0) {
            // Every incremented count is positive afterwards: the run's levels are inflated.
            for (std::int32_t z = z0; z <= z1; ++z) ++counts[z];
            const ColumnBits run = static_cast<ColumnBits>(
                (~ColumnBits{0} >> (kColumnBitCount - 1 - (z1 - z0))) << z0);
            inflated_bits_[column] |= run;
        } else {
            ColumnBits cleared = 0;  // levels whose count reached zero
            for (std::int32_t z = z0; z <= z1; ++z)
                cleared |= static_cast<ColumnBits>(static_cast<ColumnBits>(--counts[z] == 0) << z);
            inflated_bits_[column] &= static_cast<ColumnBits>(~cleared);
        }
    }
}

// Removes the inflation of occupied voxels in `leaving`, then resets those columns to unknown.
template <std::size_t N, std::size_t Z, std::size_t R>
void RollingMap<N, Z, R>::clear_columns(const Clip& leaving) {
    const Clip window = window_clip();
    unknown_layer_stale_ = true;  // the columns change places and become unknown
    for (std::int32_t y = leaving.y0; y < leaving.y1; ++y) {
        for (std::int32_t x = leaving.x0; x < leaving.x1; ++x) {
            const std::size_t base = column_index(x, y) * Z;
            for (std::int32_t z = 0; z < levels_; ++z) {
                if (table_.is_occupied(voxels_[base + static_cast<std::size_t>(z)].log_odds)) {
                    apply_kernel(CellIndex{x, y, z}, -1, window);
                }
            }
        }
    }
    for (std::int32_t y = leaving.y0; y < leaving.y1; ++y) {
        for (std::int32_t x = leaving.x0; x < leaving.x1; ++x) {
            const std::size_t column = column_index(x, y);
            std::fill_n(voxels_.begin() + static_cast<std::ptrdiff_t>(column * Z), Z, VoxelCell{});
            std::fill_n(inflation_count_.begin() + static_cast<std::ptrdiff_t>(column * Z), Z,
                        std::uint16_t{0});
            inflated_bits_[column] = 0;
            unknown_bits_[column] = band_bits_;
        }
    }
}

// Adds the inflation of occupied voxels in `source` to the cells of `target` only.
template <std::size_t N, std::size_t Z, std::size_t R>
void RollingMap<N, Z, R>::inflate_into(const Clip& source, const Clip& target) {
    for (std::int32_t y = source.y0; y < source.y1; ++y) {
        for (std::int32_t x = source.x0; x < source.x1; ++x) {
            const std::size_t base = column_index(x, y) * Z;
            for (std::int32_t z = 0; z < levels_; ++z) {
                if (table_.is_occupied(voxels_[base + static_cast<std::size_t>(z)].log_odds)) {
                    apply_kernel(CellIndex{x, y, z}, 1, target);
                }
            }
        }
    }
}

template <std::size_t N, std::size_t Z, std::size_t R>
void RollingMap<N, Z, R>::roll_x(std::int32_t new_origin) {
    const auto n = static_cast<std::int32_t>(N);
    const std::int32_t shift = new_origin - origin_x_;
    if (shift == 0) return;
    const std::int32_t reach = kernel_.reach();
    if (shift > 0) {
        clear_columns(Clip{origin_x_, origin_x_ + shift, origin_y_, origin_y_ + n});
        origin_x_ = new_origin;
        const std::int32_t edge = origin_x_ + n - shift;  // first entering column
        inflate_into(Clip{std::max(origin_x_, edge - reach), edge, origin_y_, origin_y_ + n},
                     Clip{edge, origin_x_ + n, origin_y_, origin_y_ + n});
    } else {
        clear_columns(Clip{origin_x_ + n + shift, origin_x_ + n, origin_y_, origin_y_ + n});
        origin_x_ = new_origin;
        const std::int32_t edge = origin_x_ - shift;  // first column that stayed
        inflate_into(Clip{edge, std::min(origin_x_ + n, edge + reach), origin_y_, origin_y_ + n},
                     Clip{origin_x_, edge, origin_y_, origin_y_ + n});
    }
}

template <std::size_t N, std::size_t Z, std::size_t R>
void RollingMap<N, Z, R>::roll_y(std::int32_t new_origin) {
    const auto n = static_cast<std::int32_t>(N);
    const std::int32_t shift = new_origin - origin_y_;
    if (shift == 0) return;
    const std::int32_t reach = kernel_.reach();
    if (shift > 0) {
        clear_columns(Clip{origin_x_, origin_x_ + n, origin_y_, origin_y_ + shift});
        origin_y_ = new_origin;
        const std::int32_t edge = origin_y_ + n - shift;
        inflate_into(Clip{origin_x_, origin_x_ + n, std::max(origin_y_, edge - reach), edge},
                     Clip{origin_x_, origin_x_ + n, edge, origin_y_ + n});
    } else {
        clear_columns(Clip{origin_x_, origin_x_ + n, origin_y_ + n + shift, origin_y_ + n});
        origin_y_ = new_origin;
        const std::int32_t edge = origin_y_ - shift;
        inflate_into(Clip{origin_x_, origin_x_ + n, edge, std::min(origin_y_ + n, edge + reach)},
                     Clip{origin_x_, origin_x_ + n, origin_y_, edge});
    }
}

template <std::size_t N, std::size_t Z, std::size_t R>
bool RollingMap<N, Z, R>::recenter(const Eigen::Vector3d& center) {
    if (!initialized_ || !is_sane_point(center)) return false;
    const CellIndex c = grid_.cell_of(center);
    const auto n = static_cast<std::int32_t>(N);
    const std::int32_t new_x = c.x - n / 2;
    const std::int32_t new_y = c.y - n / 2;
    if (std::abs(new_x - origin_x_) >= n || std::abs(new_y - origin_y_) >= n) {
        clear_storage();  // nothing survives a jump of a whole window
        origin_x_ = new_x;
        origin_y_ = new_y;
        return true;
    }
    roll_x(new_x);
    roll_y(new_y);
    return true;
}

template <std::size_t N, std::size_t Z, std::size_t R>
bool RollingMap<N, Z, R>::set_vehicle_position(const Eigen::Vector3d& position) {
    if (!is_sane_point(position)) return false;
    if (position != vehicle_position_) unknown_layer_stale_ = true;
    vehicle_position_ = position;
    return true;
}

template <std::size_t N, std::size_t Z, std::size_t R>
bool RollingMap<N, Z, R>::mark_occupied(const Eigen::Vector3d& p) {
    if (!initialized_ || !is_sane_point(p)) return false;
    const CellIndex c = grid_.cell_of(p);
    if (!in_window(c)) return false;
    set_voxel(c, voxel_index(c), table_.clamp_max);
    return true;
}

template <std::size_t N, std::size_t Z, std::size_t R>
void RollingMap<N, Z, R>::mark_free(const Eigen::AlignedBox3d& box) {
    if (!initialized_ || box.isEmpty() || !is_sane_point(box.min()) || !is_sane_point(box.max()))
        return;
    const CellIndex lo = grid_.cell_of(box.min());
    const CellIndex hi = grid_.cell_of(box.max());
    const auto n = static_cast<std::int32_t>(N);
    const std::int32_t x0 = std::max(lo.x, origin_x_), x1 = std::min(hi.x, origin_x_ + n - 1);
    const std::int32_t y0 = std::max(lo.y, origin_y_), y1 = std::min(hi.y, origin_y_ + n - 1);
    const std::int32_t z0 = std::max(lo.z, 0), z1 = std::min(hi.z, levels_ - 1);
    for (std::int32_t y = y0; y <= y1; ++y)
        for (std::int32_t x = x0; x <= x1; ++x)
            for (std::int32_t z = z0; z <= z1; ++z) {
                const CellIndex c{x, y, z};
                set_voxel(c, voxel_index(c), table_.clamp_min);
            }
}

template <std::size_t N, std::size_t Z, std::size_t R>
void RollingMap<N, Z, R>::mark_free_sphere(const Eigen::Vector3d& center, double radius) {
    if (!initialized_ || !is_sane_point(center) || !std::isfinite(radius) || radius < 0.0 ||
        radius > 100.0)
        return;
    const Eigen::Vector3d extent = Eigen::Vector3d::Constant(radius);
    const CellIndex lo = grid_.cell_of(center - extent);
    const CellIndex hi = grid_.cell_of(center + extent);
    const std::int8_t observed_free = table_.update(LogOddsTable::kUnknown, table_.miss);
    for (std::int32_t y = lo.y; y <= hi.y; ++y)
        for (std::int32_t x = lo.x; x <= hi.x; ++x)
            for (std::int32_t z = lo.z; z <= hi.z; ++z) {
                const CellIndex c{x, y, z};
                if (!in_window(c)) continue;
                const std::size_t v = voxel_index(c);
                if (voxels_[v].log_odds != LogOddsTable::kUnknown) continue;
                if ((grid_.center_of(c) - center).norm() > radius) continue;
                set_voxel(c, v, observed_free);
            }
}

}  // namespace kestrel::map
