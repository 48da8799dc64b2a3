#include "map/map_config.hpp"

#include <cmath>

namespace kestrel::map {

namespace {

double logit(double p) { return std::log(p / (1.0 - p)); }

std::int8_t quantize(double log_odds, double step) {
    return static_cast<std::int8_t>(std::lround(log_odds / step));
}

}  // namespace

const char* to_string(UnknownPolicy policy) {
    switch (policy) {
        case UnknownPolicy::kFree:
            return "free";
        case UnknownPolicy::kOccupied:
            return "occupied";
        case UnknownPolicy::kOccupiedNearVehicle:
            return "occupied_near_vehicle";
    }
    return "?";
}

MapConfig MapConfig::from_params(const Params& params) {
    MapConfig c;
    c.resolution = params.map_resolution;
    c.z_min = params.map_z_min;
    c.z_max = params.map_z_max;
    c.ground_z = params.map_ground_z;
    c.ceiling_enabled = params.map_ceiling_enabled;
    c.ceiling_z = params.map_ceiling_z;
    c.prob_hit = params.map_prob_hit;
    c.prob_miss = params.map_prob_miss;
    c.clamp_min = params.map_clamp_min;
    c.clamp_max = params.map_clamp_max;
    c.prob_occupied = params.map_prob_occupied;
    c.min_range = params.map_min_range;
    c.max_range = params.map_max_range;
    c.pixel_skip = params.map_pixel_skip;
    c.max_rays_per_frame = params.map_max_rays_per_frame > 0
                               ? static_cast<std::size_t>(params.map_max_rays_per_frame)
                               : 0;
    c.inflation_radius = params.map_inflation_radius;
    c.target_mask_margin = params.map_target_mask_margin;
    c.target_mask_endpoints = params.map_target_mask_endpoints;
    c.free_bubble_radius = params.map_free_bubble_radius;
    c.unknown_policy = static_cast<UnknownPolicy>(params.map_unknown_policy);
    c.unknown_near_radius = params.map_unknown_near_radius;
    c.unknown_inflation_radius = params.map_unknown_inflation_radius;
    c.guard_hit_neighbours = params.map_guard_hit_neighbours;
    c.clear_footprint = params.map_clear_footprint;
    c.footprint_radius = params.map_footprint_radius;
    return c;
}

int MapConfig::inflation_cells() const {
    return static_cast<int>(std::ceil(inflation_radius / resolution - 1e-9));
}

Status MapConfig::validate(std::size_t cells_z, std::size_t max_rays) const {
    const auto finite = [](double v) { return std::isfinite(v); };
    const auto probability = [](double p) { return std::isfinite(p) && p > 0.0 && p < 1.0; };
    if (!finite(resolution) || resolution <= 0.0 || !finite(z_min) || !finite(z_max) ||
        !(z_max > z_min) || !finite(ground_z) || !finite(ceiling_z))
        return Status::kInvalidArgument;
    // The band must fit the instantiation's z cells (a small tolerance for decimal steps).
    const double band_cells = (z_max - z_min) / resolution;
    if (band_cells > static_cast<double>(cells_z) + 1e-6) return Status::kInvalidArgument;
    if (!probability(prob_hit) || !probability(prob_miss) || !probability(clamp_min) ||
        !probability(clamp_max) || !probability(prob_occupied) || prob_hit <= 0.5 ||
        prob_miss >= 0.5 || clamp_min >= 0.5 || clamp_max <= 0.5 || prob_occupied <= 0.5 ||
        prob_occupied > clamp_max)
        return Status::kInvalidArgument;
    if (!finite(min_range) || min_range < 0.0 || !finite(max_range) || max_range <= min_range ||
        max_range / resolution >= static_cast<double>(kMaxRangeCells))
        return Status::kInvalidArgument;
    if (pixel_skip < 1 || max_rays_per_frame > max_rays) return Status::kInvalidArgument;
    if (!finite(inflation_radius) || inflation_radius < 0.0 || inflation_cells() > 10)
        return Status::kInvalidArgument;
    if (!finite(target_mask_margin) || target_mask_margin < 0.0 || !finite(free_bubble_radius) ||
        free_bubble_radius < 0.0 || !finite(unknown_near_radius) || unknown_near_radius < 0.0 ||
        !finite(footprint_radius) || footprint_radius < 0.0 || !finite(unknown_inflation_radius) ||
        unknown_inflation_radius < 0.0 || unknown_inflation_radius / resolution > 10.0 + 1e-9)
        return Status::kInvalidArgument;
    if (unknown_policy != UnknownPolicy::kFree && unknown_policy != UnknownPolicy::kOccupied &&
        unknown_policy != UnknownPolicy::kOccupiedNearVehicle)
        return Status::kInvalidArgument;
    const LogOddsTable table = LogOddsTable::from_config(*this);
    if (table.hit < 1 || table.miss > -1 || table.occupied <= 0) return Status::kInvalidArgument;
    return Status::kOk;
}

LogOddsTable LogOddsTable::from_config(const MapConfig& config) {
    LogOddsTable t;
    const double lo = logit(config.clamp_min);
    const double hi = logit(config.clamp_max);
    // The larger clamp maps to +-120 quanta, leaving -128 free for kUnknown.
    const double largest = std::fmax(std::fabs(lo), std::fabs(hi));
    t.step = largest > 0.0 && std::isfinite(largest) ? largest / 120.0 : 1.0;
    t.hit = quantize(logit(config.prob_hit), t.step);
    t.miss = quantize(logit(config.prob_miss), t.step);
    t.clamp_min = quantize(lo, t.step);
    t.clamp_max = quantize(hi, t.step);
    t.occupied = quantize(logit(config.prob_occupied), t.step);
    return t;
}

double LogOddsTable::probability(std::int8_t value) const {
    if (value == kUnknown) return 0.5;
    const double l = static_cast<double>(value) * step;
    return 1.0 / (1.0 + std::exp(-l));
}

}  // namespace kestrel::map
