// The bounded-memory rolling occupancy map: a voxel window of CellsXY x CellsXY x CellsZ cells
// that rolls with the vehicle in x and y (ring-buffer indexing: re-centring copies nothing and
// voxels that scroll out are cleared) over a fixed height band. Per voxel it keeps quantized
// log-odds (1 byte), the number of occupied voxels within the vehicle radius (the inflated
// layer, kept incrementally, 2 bytes) and a per-frame stamp (1 byte); per column it keeps three
// bit masks over z (inflated, unknown, blocked by near unknown space) that make box queries a
// few dozen word tests.
//
// Unknown space (UnknownPolicy, default kOccupiedNearVehicle):
//   Treating unknown as free (the authors' code) lets the planner cut through space occluded
//   behind an obstacle corner or beside the vehicle, and once the vehicle is close there is no
//   time left to see it. Treating unknown as occupied is safe but, with one forward-looking
//   camera, the space beside and behind the vehicle is never observed, so it could not plan a
//   sideways dodge or even leave the take-off spot before turning.
//   Kestrel therefore treats unknown voxels as not free only within `unknown_near_radius`
//   (default 1.0 m) of the vehicle's last known position, and as free beyond it. The argument:
//   the plan is recomputed at 15-20 Hz and the camera sees 4.5 m ahead, so unknown space
//   farther away than the stopping distance (about 0.9 m at 3 m/s and 5 m/s^2) will be observed
//   before the vehicle gets there; unknown space nearer than that cannot be. Two things keep
//   the near region mostly known, so sideways planning still works: the known-free bubble at
//   take-off (free_bubble_radius, default 1.0 m = the near radius) and the fact that space
//   beside the vehicle was in front of it, and observed, a moment earlier. A near unknown
//   voxel blocks every cell within unknown_inflation_radius of it (0.25 m on every board, the
//   body radius and half a voxel): the body, not only its centre, keeps out of unseen space.
//   Unknown voxels inside the last frame's target box are masked, not unseen: they block only
//   themselves (with target_mask_endpoints, only those within the person's own radius
//   horizontally). (clear_footprint, off on every board, frees the unknown voxels inside the body
//   at each frame.) Trajectory validation should still check the committed trajectory against this
//   map.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "base/reject_counter.hpp"
#include "base/status.hpp"
#include "base/time.hpp"
#include "map/inflation_kernel.hpp"
#include "map/map_config.hpp"
#include "map/map_frames.hpp"
#include "map/occupancy_query.hpp"
#include "map/voxel_grid.hpp"

namespace kestrel::map {

// The per-frame ray-merging grid: one bit per cell within kMaxRangeCells of the sensor's cell.
inline constexpr std::int32_t kMergeWidth = 2 * kMaxRangeCells + 1;
inline constexpr std::size_t kMergeCells =
    static_cast<std::size_t>(kMergeWidth) * kMergeWidth * kMergeWidth;

// The work of the near-unknown layer's last rebuild (rolling_map_unknown_impl.hpp).
struct UnknownLayerStats {
    std::uint64_t rebuilds = 0;        // since init
    std::uint32_t source_columns = 0;  // columns scanned for near unknown voxels
    std::uint32_t spread_columns = 0;  // of those, columns whose voxels block their kernel
    std::uint32_t kernel_columns = 0;  // columns of the kernel spread from each
    std::uint32_t distance_tests = 0;  // voxel-to-vehicle distances computed
};

template <std::size_t CellsXY, std::size_t CellsZ, std::size_t MaxRays>
class RollingMap final : public OccupancyQuery {
    static_assert(CellsXY >= 8 && (CellsXY & (CellsXY - 1)) == 0, "CellsXY: a power of two");
    static_assert(CellsXY <= 4096, "CellsXY too large");
    static_assert(CellsZ >= 1 && CellsZ <= 64, "CellsZ: one column must fit a 64-bit mask");
    static_assert(MaxRays >= 1 && MaxRays < (1u << 31), "MaxRays");

  public:
    using ColumnBits = std::conditional_t<(CellsZ <= 32), std::uint32_t, std::uint64_t>;
    static constexpr std::int32_t kColumnBitCount = 8 * sizeof(ColumnBits);
    static constexpr std::size_t kCellsXY = CellsXY;
    static constexpr std::size_t kCellsZ = CellsZ;
    static constexpr std::size_t kColumns = CellsXY * CellsXY;
    static constexpr std::size_t kVoxels = kColumns * CellsZ;
    static constexpr std::size_t kMaxRays = MaxRays;

    RollingMap() = default;
    RollingMap(const RollingMap&) = delete;
    RollingMap& operator=(const RollingMap&) = delete;

    // Clears the map, centres the window on `takeoff` and writes the known-free bubble there.
    // kInvalidArgument (map unusable) when the config does not fit this instantiation.
    Status init(const MapConfig& config, const Eigen::Vector3d& takeoff);
    bool initialized() const { return initialized_; }
    const MapConfig& config() const { return config_; }
    const LogOddsTable& log_odds_table() const { return table_; }
    const GridGeometry& grid() const { return grid_; }

    // --- rolling -----------------------------------------------------------------------------
    // Moves the window so that `center` lies in its middle column; voxels leaving are cleared.
    // Returns false (and does nothing) for a non-finite or absurd point.
    bool recenter(const Eigen::Vector3d& center);
    CellIndex window_origin() const { return CellIndex{origin_x_, origin_y_, 0}; }
    // Where the vehicle is, for UnknownPolicy::kOccupiedNearVehicle; integrate() sets it too.
    bool set_vehicle_position(const Eigen::Vector3d& position);
    const Eigen::Vector3d& vehicle_position() const { return vehicle_position_; }
    // Widens the near radius of unknown space (never below the configured one), e.g. to the
    // vehicle's stopping distance: unknown space it could not stop short of is not free.
    void set_unknown_near_radius(double radius) {
        const double widened =
            radius > config_.unknown_near_radius ? radius : config_.unknown_near_radius;
        if (widened != near_radius_) unknown_layer_stale_ = true;
        near_radius_ = widened;
    }
    double unknown_near_radius() const { return near_radius_; }

    // --- integration (rolling_map_integrate_impl.hpp) -----------------------------------------
    IntegrationReport integrate(const DepthFrame& frame);
    IntegrationReport integrate(const PointCloudFrame& frame);
    const RejectCounter<MapReject>& rejects() const { return rejects_; }
    Timestamp last_frame_stamp() const { return last_stamp_; }

    // --- direct writes (simulator worlds, take-off bubble) ------------------------------------
    // Voxel containing `p` becomes occupied (clamp max). False when outside the window.
    bool mark_occupied(const Eigen::Vector3d& p);
    // Every voxel whose cell overlaps `box` becomes free (clamp min), occupied ones included.
    void mark_free(const Eigen::AlignedBox3d& box);
    // Unknown voxels whose centres lie within `radius` of `center` become free (as after one
    // miss); observed voxels keep their state.
    void mark_free_sphere(const Eigen::Vector3d& center, double radius);

    // --- queries (rolling_map_query_impl.hpp) -------------------------------------------------
    double resolution() const override { return grid_.resolution(); }
    Eigen::AlignedBox3d bounds() const override;
    bool is_free(const Eigen::Vector3d& p) const override;
    bool is_box_free(const Eigen::AlignedBox3d& box) const override;
    // Every cell the segment passes through is free (false if any part leaves the window).
    bool is_segment_free(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const;
    VoxelState voxel_state(const Eigen::Vector3d& p) const;
    // Within `vehicle radius` of an occupied voxel (ignores the unknown policy and planes).
    bool is_inflated_occupied(const Eigen::Vector3d& p) const;
    // Distance from `p` to the nearest occupied voxel centre within `max_radius` (at most 10
    // cells), or +infinity when there is none (or `p` is outside).
    double nearest_occupied_distance(const Eigen::Vector3d& p, double max_radius) const;
    // Rebuilds the near-unknown layer if anything it depends on changed (every query does this
    // first; the tracker calls it at the start of a planning cycle, so the work is done there,
    // once, and not inside whichever query comes first).
    void refresh_unknown_layer() const;
    const UnknownLayerStats& unknown_layer_stats() const { return unknown_layer_stats_; }

    // Cell-level access (tests, tools). Cells outside the window report kOutside / 0.
    bool in_window(const CellIndex& c) const {
        return static_cast<std::uint32_t>(c.x - origin_x_) < CellsXY &&
               static_cast<std::uint32_t>(c.y - origin_y_) < CellsXY &&
               static_cast<std::uint32_t>(c.z) < static_cast<std::uint32_t>(levels_);
    }
    VoxelState cell_state(const CellIndex& c) const;
    std::int8_t cell_log_odds(const CellIndex& c) const {
        return in_window(c) ? voxels_[voxel_index(c)].log_odds : LogOddsTable::kUnknown;
    }
    std::uint16_t cell_inflation_count(const CellIndex& c) const {
        return in_window(c) ? inflation_count_[voxel_index(c)] : 0;
    }
    bool cell_inflated(const CellIndex& c) const {
        return in_window(c) && ((inflated_bits_[column_index(c.x, c.y)] >> c.z) & 1u) != 0;
    }
    int levels() const { return levels_; }  // z cells in use (the band)
    std::size_t ray_budget() const { return ray_budget_; }
    static constexpr std::size_t footprint_bytes() { return sizeof(RollingMap); }

  private:
    struct Clip {  // a half-open range of global x/y cells; z is always the band
        std::int32_t x0, x1, y0, y1;
    };

    std::size_t column_index(std::int32_t x, std::int32_t y) const {
        const std::size_t rx = static_cast<std::uint32_t>(x) & (CellsXY - 1);
        const std::size_t ry = static_cast<std::uint32_t>(y) & (CellsXY - 1);
        return ry * CellsXY + rx;
    }
    std::size_t voxel_index(const CellIndex& c) const {
        return column_index(c.x, c.y) * CellsZ + static_cast<std::size_t>(c.z);
    }
    Clip window_clip() const {
        const auto n = static_cast<std::int32_t>(CellsXY);
        return Clip{origin_x_, origin_x_ + n, origin_y_, origin_y_ + n};
    }
    static ColumnBits level_range(std::int32_t lo, std::int32_t hi);  // bits lo..hi inclusive

    // rolling_map_update_impl.hpp
    void clear_storage();
    void set_voxel(const CellIndex& c, std::size_t v, std::int8_t value);
    void apply_kernel(const CellIndex& c, int delta, const Clip& clip);
    void roll_x(std::int32_t new_origin);
    void roll_y(std::int32_t new_origin);
    void clear_columns(const Clip& leaving);
    void inflate_into(const Clip& source, const Clip& target);
    bool unknown_blocks(const CellIndex& c) const;
    ColumnBits near_only(std::int32_t x, std::int32_t y, ColumnBits bits, double radius) const;
    // Levels of column (x, y) inside the last frame's target box (0 outside it or without one).
    ColumnBits target_levels(std::int32_t x, std::int32_t y) const;
    void note_target_box(bool enabled, const Eigen::AlignedBox3d& box);
    Eigen::AlignedBox3d exempt_box(const Eigen::AlignedBox3d& masked) const;

    // rolling_map_integrate_impl.hpp
    bool accept_frame(Timestamp stamp, const BodyPose& body, const Eigen::Isometry3d& extrinsic,
                      const TargetMask& target, IntegrationReport& report,
                      Eigen::Isometry3d& sensor_to_world);
    void begin_frame(const Eigen::Vector3d& sensor_origin);
    void add_reading(const Eigen::Vector3d& endpoint, bool hit, IntegrationReport& report);
    // A reading on the masked target: its ray clears space up to where it enters the target's
    // box (`entry` of the way along `ray`, which is `range` long), never beyond max_range.
    void add_masked_reading(const Eigen::Vector3d& ray, double range, double entry,
                            IntegrationReport& report);
    double endpoint_mask_entry(const TargetMask& target, const Eigen::Vector3d& endpoint,
                               double range) const;
    CellIndex ray_end_cell(std::uint32_t ray) const;  // a rays_ entry's endpoint cell
    void cast_rays(IntegrationReport& report);
    void guard_neighbours(const CellIndex& e, std::uint8_t hit_code, std::uint8_t guard_code);
    void end_frame(Timestamp stamp, const Eigen::Vector3d& body_position,
                   IntegrationReport& report);

    // Voxel storage; index = column * CellsZ + z, column = (y mod N) * N + (x mod N).
    // Log-odds and stamp live together (a ray step reads both).
    struct VoxelCell {  // together: a ray step touches one cache line, not two
        std::int8_t log_odds = LogOddsTable::kUnknown;
        std::uint8_t stamp = 0;  // the frame that last updated it, see begin_frame()
    };
    std::array<VoxelCell, kVoxels> voxels_{};
    std::array<std::uint16_t, kVoxels> inflation_count_{};
    std::array<ColumnBits, kColumns> inflated_bits_{};  // inflation count > 0
    std::array<ColumnBits, kColumns> unknown_bits_{};   // never observed
    // The cells near unknown space blocks (rolling_map_unknown_impl.hpp): a cache, rebuilt by
    // the first query after anything it depends on changed, hence mutable (so queries must not
    // run on two threads at once; only the planning lane uses the tracker's map). Only the
    // columns of unknown_layer_clip_ (global cells) can hold bits.
    mutable std::array<ColumnBits, kColumns> near_unknown_bits_{};
    mutable Clip unknown_layer_clip_{0, 0, 0, 0};
    mutable bool unknown_layer_stale_ = true;
    mutable UnknownLayerStats unknown_layer_stats_;
    ColumnBits plane_bits_ = 0;  // levels blocked by ground/ceiling planes (with the radius)
    ColumnBits band_bits_ = 0;   // levels in the band

    // Per-frame ray merging: endpoint cells relative to the sensor's cell, one bit per kind.
    std::array<std::uint64_t, (kMergeCells + 63) / 64> merge_hit_{};
    std::array<std::uint64_t, (kMergeCells + 63) / 64> merge_clear_{};
    std::array<std::uint32_t, MaxRays> rays_{};  // merge index | kRayHitFlag
    std::size_t ray_count_ = 0;
    std::size_t ray_budget_ = MaxRays;
    CellIndex sensor_cell_;
    Eigen::Vector3d sensor_origin_ = Eigen::Vector3d::Zero();
    std::uint8_t frame_tag_ = 0;  // stamps: 3 * tag (hit), 3 * tag + 1 (miss), + 2 (guarded)

    InflationKernel kernel_;
    InflationKernel unknown_kernel_;  // by columns: what a near unknown voxel blocks
    MapConfig config_;
    LogOddsTable table_;
    GridGeometry grid_;
    std::int32_t levels_ = 0;
    std::int32_t origin_x_ = 0;
    std::int32_t origin_y_ = 0;
    Eigen::Vector3d vehicle_position_ = Eigen::Vector3d::Zero();
    double near_radius_ = 0.0;
    // The masked person's box of the last frame, in cells. Unknown voxels inside it are unknown
    // because they were masked, not unseen: they block as usual but do not inflate into the
    // space around the person (the minimum target distance keeps the vehicle off them).
    CellIndex target_lo_;
    CellIndex target_hi_;
    bool target_box_valid_ = false;
    Timestamp last_stamp_;
    bool has_frame_ = false;
    bool initialized_ = false;
    RejectCounter<MapReject> rejects_;
};

}  // namespace kestrel::map

#include "map/rolling_map_integrate_impl.hpp"
#include "map/rolling_map_query_impl.hpp"
#include "map/rolling_map_unknown_impl.hpp"
#include "map/rolling_map_update_impl.hpp"
