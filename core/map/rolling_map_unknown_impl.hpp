#pragma once

// RollingMap, part 4 of 4: the layer of cells that near unknown space blocks. Included at the
// end of rolling_map.hpp; do not include directly.
//
// A near unknown voxel blocks every cell within unknown_inflation_radius of it. Looking for one
// around every queried cell costs a kernel of columns per query (a search makes tens of
// thousands), so the blocked cells are written once into a bit layer, by columns like the
// inflated layer, and a query tests one bit per column. The layer is a cache: anything that
// changes what it depends on (unknown voxels, the window, the vehicle's position, the near
// radius, the masked box) marks it stale, and the next query rebuilds it.

#include <algorithm>
#include <cmath>

#include "map/rolling_map.hpp"

namespace kestrel::map {

// The levels of `bits` in column (x, y) whose voxel centres lie within `radius` of the vehicle.
template <std::size_t N, std::size_t Z, std::size_t R>
typename RollingMap<N, Z, R>::ColumnBits RollingMap<N, Z, R>::near_only(std::int32_t x,
                                                                        std::int32_t y,
                                                                        ColumnBits bits,
                                                                        double radius) const {
    if (bits == 0) return 0;
    const auto within = [&](std::int32_t z) {
        ++unknown_layer_stats_.distance_tests;
        return rolling_map_detail::squared_distance(grid_.center_of(CellIndex{x, y, z}),
                                                    vehicle_position_) <= radius * radius;
    };
    // The distance to a column's voxel centres falls then rises along z, so when the lowest and
    // the highest level are within the radius every level between them is (also in rounding:
    // each step of the computation is monotone).
    const auto lowest = static_cast<std::int32_t>(__builtin_ctzll(bits));
    const auto highest = static_cast<std::int32_t>(63 - __builtin_clzll(bits));
    if (within(lowest) && within(highest)) return bits;
    ColumnBits blocked = 0;
    while (bits != 0) {
        const auto z = static_cast<std::int32_t>(__builtin_ctzll(bits));
        bits &= static_cast<ColumnBits>(bits - 1);
        if (within(z)) blocked |= static_cast<ColumnBits>(ColumnBits{1} << z);
    }
    return blocked;
}

// Source columns: those within the near radius of the vehicle (a cell's margin covers the
// voxel centres' offsets). An unmasked near unknown voxel blocks the kernel around it (by
// columns: the column's levels grown by the kernel's half height there); a masked one, inside
// the last frame's target box, hides the person rather than unseen obstacles, so it blocks only
// itself and is near within the configured radius only, not the widened one. Work: at most the
// window's columns, each with its unknown levels and the kernel's columns.
template <std::size_t N, std::size_t Z, std::size_t R>
void RollingMap<N, Z, R>::refresh_unknown_layer() const {
    if (!unknown_layer_stale_) return;
    unknown_layer_stale_ = false;
    for (std::int32_t y = unknown_layer_clip_.y0; y < unknown_layer_clip_.y1; ++y)
        for (std::int32_t x = unknown_layer_clip_.x0; x < unknown_layer_clip_.x1; ++x)
            near_unknown_bits_[column_index(x, y)] = 0;
    unknown_layer_clip_ = Clip{0, 0, 0, 0};
    UnknownLayerStats& stats = unknown_layer_stats_;
    ++stats.rebuilds;
    stats.source_columns = 0;
    stats.spread_columns = 0;
    stats.distance_tests = 0;
    stats.kernel_columns =
        static_cast<std::uint32_t>(unknown_kernel_.columns_end() - unknown_kernel_.columns_begin());
    if (!initialized_ || config_.unknown_policy != UnknownPolicy::kOccupiedNearVehicle) return;

    const Clip window = window_clip();
    const CellIndex v = grid_.cell_of(vehicle_position_);
    const double span_cells = std::ceil(near_radius_ / grid_.resolution()) + 1.0;
    const auto span = static_cast<std::int32_t>(std::min(span_cells, static_cast<double>(N)));
    const Clip source{std::max(v.x - span, window.x0), std::min(v.x + span + 1, window.x1),
                      std::max(v.y - span, window.y0), std::min(v.y + span + 1, window.y1)};
    if (source.x0 >= source.x1 || source.y0 >= source.y1) return;
    stats.source_columns =
        static_cast<std::uint32_t>((source.x1 - source.x0) * (source.y1 - source.y0));
    const std::int32_t reach = unknown_kernel_.reach();
    unknown_layer_clip_ =
        Clip{std::max(source.x0 - reach, window.x0), std::min(source.x1 + reach, window.x1),
             std::max(source.y0 - reach, window.y0), std::min(source.y1 + reach, window.y1)};

    // The near levels grown by 0..reach levels (a kernel column's half height is at most reach).
    std::array<ColumnBits, InflationKernel::kMaxReach + 1> grown{};
    const auto last_grown = static_cast<std::size_t>(reach);
    for (std::int32_t y = source.y0; y < source.y1; ++y) {
        for (std::int32_t x = source.x0; x < source.x1; ++x) {
            const ColumnBits unknown = unknown_bits_[column_index(x, y)];
            if (unknown == 0) continue;
            const ColumnBits in_target = target_levels(x, y);
            const ColumnBits masked = unknown & in_target;
            if (masked != 0)
                near_unknown_bits_[column_index(x, y)] |=
                    near_only(x, y, masked, config_.unknown_near_radius);
            const ColumnBits spread =
                near_only(x, y, static_cast<ColumnBits>(unknown & ~in_target), near_radius_);
            if (spread == 0) continue;
            ++stats.spread_columns;
            grown[0] = spread;
            for (std::size_t h = 1; h <= last_grown; ++h)
                grown[h] = static_cast<ColumnBits>(grown[h - 1] | (grown[h - 1] << 1) |
                                                   (grown[h - 1] >> 1));
            for (const KernelColumn* k = unknown_kernel_.columns_begin();
                 k != unknown_kernel_.columns_end(); ++k) {
                const std::int32_t tx = x + k->dx;
                const std::int32_t ty = y + k->dy;
                if (tx < window.x0 || tx >= window.x1 || ty < window.y0 || ty >= window.y1)
                    continue;
                near_unknown_bits_[column_index(tx, ty)] |=
                    grown[static_cast<std::size_t>(k->half_height)];
            }
        }
    }
}

}  // namespace kestrel::map
