// The map's parameters, taken from the run-time parameter set and checked once against the
// capacities of the map instantiation that will use them.
#pragma once

#include <cstddef>
#include <cstdint>

#include "base/status.hpp"
#include "params/params.hpp"

namespace kestrel::map {

// What queries say about voxels that no sensor has observed yet. See rolling_map.hpp for the
// rationale of Kestrel's default, kOccupiedNearVehicle.
enum class UnknownPolicy : std::uint8_t {
    kFree = 0,                 // optimistic, as the authors' code; unsafe near occlusions
    kOccupied = 1,             // pessimistic; blocks sideways moves with a forward camera
    kOccupiedNearVehicle = 2,  // Kestrel: unknown is not free within a radius of the vehicle
};
const char* to_string(UnknownPolicy policy);

// Largest ray length in cells that the per-frame ray-merging grid can hold (max_range /
// resolution must stay below it).
inline constexpr int kMaxRangeCells = 62;
// Largest inflation kernel (offsets within the vehicle radius): radius up to 10 cells.
inline constexpr std::size_t kMaxKernelOffsets = 4224;

struct MapConfig {
    double resolution = 0.1;
    double z_min = -0.2;
    double z_max = 3.0;
    double ground_z = 0.0;
    bool ceiling_enabled = false;
    double ceiling_z = 3.0;
    double prob_hit = 0.65;
    double prob_miss = 0.35;
    double clamp_min = 0.12;
    double clamp_max = 0.90;
    double prob_occupied = 0.80;
    double min_range = 0.2;
    double max_range = 4.5;
    int pixel_skip = 4;
    std::size_t max_rays_per_frame = 0;  // 0: the map instantiation's capacity
    double inflation_radius = 0.35;
    double target_mask_margin = 0.3;
    bool target_mask_endpoints = false;
    double free_bubble_radius = 1.0;
    UnknownPolicy unknown_policy = UnknownPolicy::kOccupiedNearVehicle;
    double unknown_near_radius = 1.0;
    double unknown_inflation_radius = 0.0;  // near unknown also blocks cells this close
    bool guard_hit_neighbours = false;      // see RollingMap::guard_neighbours
    bool clear_footprint = true;
    double footprint_radius = 0.2;  // cleared around the body (capped at inflation_radius)

    static MapConfig from_params(const Params& params);
    // kInvalidArgument when a value is out of its domain, the z band needs more than `cells_z`
    // cells, or the ray budget exceeds `max_rays` (the instantiation's capacity).
    Status validate(std::size_t cells_z, std::size_t max_rays) const;
    // Cells of the inflation radius, rounded up.
    int inflation_cells() const;
};

// Log-odds quantized to int8: one byte per voxel. kUnknown marks a voxel never observed; an
// observed voxel starts from the prior 0 (probability 0.5) at its first update.
struct LogOddsTable {
    static constexpr std::int8_t kUnknown = -128;
    std::int8_t hit = 0;
    std::int8_t miss = 0;
    std::int8_t clamp_min = 0;
    std::int8_t clamp_max = 0;
    std::int8_t occupied = 0;  // occupied when value >= occupied
    double step = 1.0;         // log-odds per quantum

    static LogOddsTable from_config(const MapConfig& config);
    std::int8_t update(std::int8_t value, std::int8_t delta) const {
        const int base = value == kUnknown ? 0 : value;
        int next = base + delta;
        if (next < clamp_min) next = clamp_min;
        if (next > clamp_max) next = clamp_max;
        return static_cast<std::int8_t>(next);
    }
    bool is_occupied(std::int8_t value) const { return value != kUnknown && value >= occupied; }
    double probability(std::int8_t value) const;
};

}  // namespace kestrel::map
