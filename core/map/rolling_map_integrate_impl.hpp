#pragma once

// RollingMap, part 3 of 4: integrating depth images and point clouds. Included at the end of
// rolling_map.hpp; do not include directly.
//
// A frame is integrated in three passes, so that each voxel changes at most once per frame per
// kind and a hit wins over a miss:
//   1. readings -> endpoints: invalid (zero, NaN, Inf, nearer than min_range) readings are
//      dropped; a reading beyond max_range becomes a clear-only endpoint at max_range, a
//      reading on the masked target one where its ray enters the target's box (also capped at
//      max_range); endpoints falling in the same voxel (per kind) are merged into
//      one ray. A frame never casts more rays than it has readings, and a masked reading's
//      ray is shorter than the hit it replaces.
//   2. every hit voxel is updated once (stamped "hit this frame"); with guard_hit_neighbours
//      its 26 neighbours not hit are stamped "guarded" (see guard_neighbours).
//   3. one DDA ray per merged endpoint, from the sensor origin to the endpoint voxel's centre:
//      each traversed voxel not stamped this frame gets one miss (a hit ray's end voxel is not
//      missed; a clear ray's end voxel is).
// Merging keys on global cells and every ray runs on the world-fixed lattice, so the updates
// of a voxel do not depend on where the window is (rolling equivalence).

#include <algorithm>
#include <cmath>

#include "map/rolling_map.hpp"
#include "map/target_mask.hpp"

namespace kestrel::map {

namespace rolling_map_detail {
inline constexpr std::uint32_t kRayHitFlag = 0x80000000u;
}  // namespace rolling_map_detail

template <std::size_t N, std::size_t Z, std::size_t R>
bool RollingMap<N, Z, R>::accept_frame(Timestamp stamp, const BodyPose& body,
                                       const Eigen::Isometry3d& extrinsic, const TargetMask& target,
                                       IntegrationReport& report,
                                       Eigen::Isometry3d& sensor_to_world) {
    const double q_norm = body.orientation.coeffs().norm();
    const bool target_ok =
        !target.enabled ||
        (is_sane_point(target.center) && std::isfinite(target.radius) && target.radius >= 0.0 &&
         std::isfinite(target.height) && target.height >= 0.0);
    if (!is_sane_point(body.position) || !std::isfinite(q_norm) || q_norm < 0.9 || q_norm > 1.1 ||
        !extrinsic.matrix().allFinite() || extrinsic.translation().cwiseAbs().maxCoeff() > 100.0 ||
        !target_ok) {
        rejects_.count(MapReject::kFrameNotFinite);
        report.status = Status::kNotFinite;
        return false;
    }
    if (has_frame_ && stamp <= last_stamp_) {
        rejects_.count(MapReject::kFrameOutOfOrder);
        report.status = Status::kOutOfOrder;
        return false;
    }
    sensor_to_world =
        Eigen::Translation3d(body.position) * body.orientation.normalized() * extrinsic;
    return true;
}

template <std::size_t N, std::size_t Z, std::size_t R>
void RollingMap<N, Z, R>::begin_frame(const Eigen::Vector3d& sensor_origin) {
    sensor_origin_ = sensor_origin;
    sensor_cell_ = grid_.cell_of(sensor_origin);
    ray_count_ = 0;
    ++frame_tag_;
    if (frame_tag_ > 84) {  // stamps 3..254 are used up: start again from clean stamps
        for (VoxelCell& cell : voxels_) cell.stamp = 0;
        frame_tag_ = 1;
    }
}

template <std::size_t N, std::size_t Z, std::size_t R>
void RollingMap<N, Z, R>::add_reading(const Eigen::Vector3d& endpoint, bool hit,
                                      IntegrationReport& report) {
    const CellIndex e = grid_.cell_of(endpoint);
    const std::int32_t dx = e.x - sensor_cell_.x + kMaxRangeCells;
    const std::int32_t dy = e.y - sensor_cell_.y + kMaxRangeCells;
    const std::int32_t dz = e.z - sensor_cell_.z + kMaxRangeCells;
    // max_range < kMaxRangeCells cells (validated), so this cannot fail; keep it cheap anyway.
    if (static_cast<std::uint32_t>(dx) >= static_cast<std::uint32_t>(kMergeWidth) ||
        static_cast<std::uint32_t>(dy) >= static_cast<std::uint32_t>(kMergeWidth) ||
        static_cast<std::uint32_t>(dz) >= static_cast<std::uint32_t>(kMergeWidth)) {
        return;
    }
    const auto index = static_cast<std::uint32_t>(dx + kMergeWidth * (dy + kMergeWidth * dz));
    std::uint64_t& word = (hit ? merge_hit_ : merge_clear_)[index >> 6];
    const std::uint64_t bit = std::uint64_t{1} << (index & 63u);
    if ((word & bit) != 0) return;  // merged with an earlier ray
    if (ray_count_ >= ray_budget_) {
        ++report.rays_over_budget;
        rejects_.count(MapReject::kRayOverBudget);
        return;
    }
    word |= bit;
    rays_[ray_count_++] = index | (hit ? rolling_map_detail::kRayHitFlag : 0u);
}

// The ray crossed free space before it met the person: without the clear, the space between
// the vehicle and the person it follows would stay unknown (and, within the near radius, block).
template <std::size_t N, std::size_t Z, std::size_t R>
void RollingMap<N, Z, R>::add_masked_reading(const Eigen::Vector3d& ray, double range, double entry,
                                             IntegrationReport& report) {
    ++report.readings_masked;
    rejects_.count(MapReject::kReadingMasked);
    const double clear = std::min(entry * range, config_.max_range);
    if (clear >= config_.min_range)
        add_reading(sensor_origin_ + ray * (clear / range), false, report);
}

// map_target_mask_endpoints: a reading ending on the person clears its ray up to a voxel
// diagonal short of the endpoint (so the person's own voxel takes no miss); -1 when the reading
// is not on the person.
template <std::size_t N, std::size_t Z, std::size_t R>
double RollingMap<N, Z, R>::endpoint_mask_entry(const TargetMask& target,
                                                const Eigen::Vector3d& endpoint,
                                                double range) const {
    if (!on_target(target, config_.target_mask_margin, endpoint)) return -1.0;
    const double short_of = 1.7320508075688772 * grid_.resolution();
    return std::max(range - short_of, 0.0) / range;
}

template <std::size_t N, std::size_t Z, std::size_t R>
CellIndex RollingMap<N, Z, R>::ray_end_cell(std::uint32_t ray) const {
    const std::uint32_t index = ray & ~rolling_map_detail::kRayHitFlag;
    const auto w = static_cast<std::uint32_t>(kMergeWidth);
    return CellIndex{sensor_cell_.x + static_cast<std::int32_t>(index % w) - kMaxRangeCells,
                     sensor_cell_.y + static_cast<std::int32_t>((index / w) % w) - kMaxRangeCells,
                     sensor_cell_.z + static_cast<std::int32_t>(index / (w * w)) - kMaxRangeCells};
}

template <std::size_t N, std::size_t Z, std::size_t R>
void RollingMap<N, Z, R>::cast_rays(IntegrationReport& report) {
    const auto hit_code = static_cast<std::uint8_t>(3 * frame_tag_);
    const auto miss_code = static_cast<std::uint8_t>(3 * frame_tag_ + 1);
    const auto guard_code = static_cast<std::uint8_t>(3 * frame_tag_ + 2);
    const bool guard = config_.guard_hit_neighbours;
    for (std::size_t i = 0; i < ray_count_; ++i) {
        if ((rays_[i] & rolling_map_detail::kRayHitFlag) == 0) continue;
        const CellIndex e = ray_end_cell(rays_[i]);
        // Before the hit: a guard stamp never hides a later hit (only hit stamps do).
        if (guard) guard_neighbours(e, hit_code, guard_code);
        if (!in_window(e)) continue;
        const std::size_t v = voxel_index(e);
        if (voxels_[v].stamp == hit_code) continue;
        set_voxel(e, v, table_.update(voxels_[v].log_odds, table_.hit));
        voxels_[v].stamp = hit_code;
        ++report.voxels_hit;
    }
    // Most steps land on voxels this frame already cleared (rays fan out from one point), so
    // the per-step path stays short: no window test when both ends are inside (the window is
    // convex), and no voxel write when the update leaves the value as it is (already at the
    // free clamp).
    const bool sensor_inside = in_window(sensor_cell_);
    for (std::size_t i = 0; i < ray_count_; ++i) {
        const bool hit = (rays_[i] & rolling_map_detail::kRayHitFlag) != 0;
        const CellIndex e = ray_end_cell(rays_[i]);
        const auto clear = [&](const CellIndex& c) {
            const std::size_t v = voxel_index(c);
            const std::uint8_t s = voxels_[v].stamp;
            if (s == hit_code || s == miss_code || s == guard_code) return;
            voxels_[v].stamp = miss_code;
            const std::int8_t old = voxels_[v].log_odds;
            const std::int8_t updated = table_.update(old, table_.miss);
            if (updated != old) set_voxel(c, v, updated);
            ++report.voxels_missed;
        };
        const Eigen::Vector3d end_point = grid_.center_of(e);
        if (sensor_inside && in_window(e)) {
            report.ray_steps +=
                traverse_segment(grid_, sensor_origin_, end_point, [&](const CellIndex& c) {
                    if (!(hit && c == e)) clear(c);
                    return true;
                });
        } else {
            bool entered = false;
            report.ray_steps +=
                traverse_segment(grid_, sensor_origin_, end_point, [&](const CellIndex& c) {
                    if (!in_window(c)) return !entered;  // the window is convex: once out, done
                    entered = true;
                    if (!(hit && c == e)) clear(c);
                    return true;
                });
        }
        const std::uint32_t index = rays_[i] & ~rolling_map_detail::kRayHitFlag;
        (hit ? merge_hit_ : merge_clear_)[index >> 6] &= ~(std::uint64_t{1} << (index & 63u));
    }
    report.rays_cast = static_cast<std::uint32_t>(ray_count_);
    ray_count_ = 0;
}

// A voxel beside a hit voxel usually straddles the same surface. A ray that passes by the
// surface (a silhouette's edge, seen at a grazing angle) crosses such a voxel's free part, and
// its miss would erode the obstacle's flank, the very side a vehicle flying past it comes
// nearest to. So those voxels get no miss in a frame that hit their neighbour. Every hit
// endpoint counts, in the window or not, so a voxel's updates do not depend on where the window
// is. Free space lost this way lies within the inflation radius of the hit anyway.
template <std::size_t N, std::size_t Z, std::size_t R>
void RollingMap<N, Z, R>::guard_neighbours(const CellIndex& e, std::uint8_t hit_code,
                                           std::uint8_t guard_code) {
    // By columns: the three levels of a column are adjacent in memory.
    const std::int32_t z0 = std::max<std::int32_t>(e.z - 1, 0);
    const std::int32_t z1 = std::min<std::int32_t>(e.z + 1, levels_ - 1);
    if (z0 > z1) return;
    for (std::int32_t y = e.y - 1; y <= e.y + 1; ++y) {
        if (static_cast<std::uint32_t>(y - origin_y_) >= N) continue;
        for (std::int32_t x = e.x - 1; x <= e.x + 1; ++x) {
            if (static_cast<std::uint32_t>(x - origin_x_) >= N) continue;
            VoxelCell* column = voxels_.data() + column_index(x, y) * Z;
            for (std::int32_t z = z0; z <= z1; ++z) {
                std::uint8_t& stamp = column[z].stamp;
                if (stamp != hit_code) stamp = guard_code;
            }
        }
    }
}

// The unknown voxels exempt from inflation and widening: the masked box, or with
// map_target_mask_endpoints only the person's own radius (the margin round them is observed).
template <std::size_t N, std::size_t Z, std::size_t R>
Eigen::AlignedBox3d RollingMap<N, Z, R>::exempt_box(const Eigen::AlignedBox3d& masked) const {
    if (!config_.target_mask_endpoints) return masked;
    Eigen::AlignedBox3d exempt = masked;
    exempt.min().template head<2>().array() += config_.target_mask_margin;
    exempt.max().template head<2>().array() -= config_.target_mask_margin;
    return exempt;
}

template <std::size_t N, std::size_t Z, std::size_t R>
void RollingMap<N, Z, R>::note_target_box(bool enabled, const Eigen::AlignedBox3d& box) {
    target_box_valid_ = enabled && box.min().allFinite() && box.max().allFinite();
    unknown_layer_stale_ = true;
    if (!target_box_valid_) return;
    target_lo_ = grid_.cell_of(box.min());
    target_hi_ = grid_.cell_of(box.max());
}

template <std::size_t N, std::size_t Z, std::size_t R>
void RollingMap<N, Z, R>::end_frame(Timestamp stamp, const Eigen::Vector3d& body_position,
                                    IntegrationReport& report) {
    if (config_.clear_footprint) {
        // The vehicle's own body is free space (anything there would be a collision); only
        // unknown voxels change. Not the whole inflation radius: an unseen surface may lie there.
        const CellIndex b = grid_.cell_of(body_position);
        const std::int8_t observed_free = table_.update(LogOddsTable::kUnknown, table_.miss);
        // The kernel reaches the inflation radius only.
        const double cells =
            std::min(config_.footprint_radius, config_.inflation_radius) / grid_.resolution();
        const double limit = cells * cells + 1e-6;
        for (const KernelOffset& o : kernel_) {
            if (static_cast<double>(o.dx * o.dx + o.dy * o.dy + o.dz * o.dz) > limit) continue;
            const CellIndex c{b.x + o.dx, b.y + o.dy, b.z + o.dz};
            if (!in_window(c)) continue;
            const std::size_t v = voxel_index(c);
            if (voxels_[v].log_odds == LogOddsTable::kUnknown) set_voxel(c, v, observed_free);
        }
    }
    last_stamp_ = stamp;
    has_frame_ = true;
    if (body_position != vehicle_position_) unknown_layer_stale_ = true;
    vehicle_position_ = body_position;
    report.status = report.rays_over_budget > 0 ? Status::kBudgetExhausted : Status::kOk;
}

template <std::size_t N, std::size_t Z, std::size_t R>
IntegrationReport RollingMap<N, Z, R>::integrate(const DepthFrame& frame) {
    IntegrationReport report;
    const PinholeIntrinsics& k = frame.intrinsics;
    const int stride = frame.row_stride == 0 ? frame.width : frame.row_stride;
    if (!initialized_ || frame.depth_mm == nullptr || frame.width <= 0 || frame.height <= 0 ||
        frame.width > 16384 || frame.height > 16384 || stride < frame.width ||
        !std::isfinite(k.fx) || !std::isfinite(k.fy) || !(k.fx > 0.0) || !(k.fy > 0.0) ||
        !std::isfinite(k.cx) || !std::isfinite(k.cy)) {
        rejects_.count(MapReject::kFrameMalformed);
        report.status = initialized_ ? Status::kInvalidArgument : Status::kNotReady;
        return report;
    }
    Eigen::Isometry3d camera_to_world;
    if (!accept_frame(frame.stamp, frame.body, frame.camera_to_body, frame.target, report,
                      camera_to_world))
        return report;
    const ImageMask mask = project_target_mask(frame.target, config_.target_mask_margin,
                                               camera_to_world, k, frame.width, frame.height);
    const Eigen::AlignedBox3d masked_box = target_box(frame.target, config_.target_mask_margin);
    note_target_box(frame.target.enabled, exempt_box(masked_box));
    const Eigen::Matrix3d rotation = camera_to_world.linear();
    const Eigen::Vector3d origin = camera_to_world.translation();
    begin_frame(origin);
    const double inv_fx = 1.0 / k.fx;
    const double inv_fy = 1.0 / k.fy;
    const double min_range = config_.min_range;
    const double max_range = config_.max_range;
    const int skip = config_.pixel_skip;
    for (int v = 0; v < frame.height; v += skip) {
        const std::uint16_t* row =
            frame.depth_mm + static_cast<std::ptrdiff_t>(v) * static_cast<std::ptrdiff_t>(stride);
        const double b = (v - k.cy) * inv_fy;
        for (int u = 0; u < frame.width; u += skip) {
            ++report.readings;
            const std::uint16_t mm = row[u];
            if (mm == 0) {
                ++report.readings_invalid;
                rejects_.count(MapReject::kReadingInvalid);
                continue;
            }
            const double depth = static_cast<double>(mm) * 1e-3;
            const double a = (u - k.cx) * inv_fx;
            const double range = depth * std::sqrt(1.0 + a * a + b * b);
            if (range < min_range) {
                ++report.readings_too_near;
                rejects_.count(MapReject::kReadingTooNear);
                continue;
            }
            Eigen::Vector3d point(a * depth, b * depth, depth);
            if (mask.contains(u, v, depth)) {
                // Exactly where the ray enters the box, not at the depth of its nearest corner:
                // off the optical axis or with the camera tilted (the vehicle accelerating)
                // that plane lies well short of the box's near side, and the voxels in between
                // stayed unknown.
                const Eigen::Vector3d ray = rotation * point;
                const double entry = config_.target_mask_endpoints
                                         ? endpoint_mask_entry(frame.target, origin + ray, range)
                                         : segment_box_entry(masked_box, origin, ray);
                if (entry >= 0.0) {
                    add_masked_reading(ray, range, entry, report);
                    continue;
                }
            }
            const bool hit = range <= max_range;
            if (hit) {
                ++report.readings_hit;
            } else {
                point *= max_range / range;
                ++report.readings_clear;
            }
            add_reading(rotation * point + origin, hit, report);
        }
    }
    cast_rays(report);
    end_frame(frame.stamp, frame.body.position, report);
    return report;
}

template <std::size_t N, std::size_t Z, std::size_t R>
IntegrationReport RollingMap<N, Z, R>::integrate(const PointCloudFrame& frame) {
    IntegrationReport report;
    if (!initialized_ || (frame.points == nullptr && frame.count > 0) || frame.count > 100000000u) {
        rejects_.count(MapReject::kFrameMalformed);
        report.status = initialized_ ? Status::kInvalidArgument : Status::kNotReady;
        return report;
    }
    Eigen::Isometry3d sensor_to_world;
    if (!accept_frame(frame.stamp, frame.body, frame.sensor_to_body, frame.target, report,
                      sensor_to_world))
        return report;
    const Eigen::AlignedBox3d masked_box = target_box(frame.target, config_.target_mask_margin);
    note_target_box(frame.target.enabled, exempt_box(masked_box));
    const Eigen::Matrix3d rotation = sensor_to_world.linear();
    const Eigen::Vector3d origin = sensor_to_world.translation();
    begin_frame(origin);
    for (std::size_t i = 0; i < frame.count; ++i) {
        ++report.readings;
        Eigen::Vector3d point = frame.points[i];
        const double range = point.norm();
        if (!point.allFinite() || !std::isfinite(range) || range == 0.0) {
            ++report.readings_invalid;
            rejects_.count(MapReject::kReadingInvalid);
            continue;
        }
        if (range < config_.min_range) {
            ++report.readings_too_near;
            rejects_.count(MapReject::kReadingTooNear);
            continue;
        }
        const Eigen::Vector3d world = rotation * point + origin;
        if (frame.target.enabled && config_.target_mask_endpoints) {
            const double entry = endpoint_mask_entry(frame.target, world, range);
            if (entry >= 0.0) {
                add_masked_reading(world - origin, range, entry, report);
                continue;
            }
        } else if (frame.target.enabled && masked_box.contains(world)) {
            const Eigen::Vector3d ray = world - origin;
            add_masked_reading(ray, range,
                               std::max(segment_box_entry(masked_box, origin, ray), 0.0), report);
            continue;
        }
        const bool hit = range <= config_.max_range;
        if (hit) {
            ++report.readings_hit;
            add_reading(world, true, report);
        } else {
            point *= config_.max_range / range;
            ++report.readings_clear;
            add_reading(rotation * point + origin, false, report);
        }
    }
    cast_rays(report);
    end_frame(frame.stamp, frame.body.position, report);
    return report;
}

}  // namespace kestrel::map
