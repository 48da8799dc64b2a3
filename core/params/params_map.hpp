// Run-time parameters of core/map: X(type, name, default, min, max, description), see
// param_list.hpp. Names start with "map_".
#pragma once

#define KESTREL_MAP_PARAMS(X)                                                                     \
    X(double, map_resolution, 0.1, 0.02, 1.0, "voxel edge length, m")                             \
    X(double, map_z_min, -0.2, -100.0, 100.0, "bottom of the mapped height band, m")              \
    X(double, map_z_max, 3.0, -100.0, 100.0, "top of the mapped height band, m (cells must fit)") \
    X(double, map_ground_z, 0.0, -100.0, 100.0, "ground plane height: nothing is free below it")  \
    X(bool, map_ceiling_enabled, false, 0, 1, "treat map_ceiling_z as a ceiling plane")           \
    X(double, map_ceiling_z, 3.0, -100.0, 100.0, "ceiling plane height when enabled, m")          \
    X(double, map_prob_hit, 0.65, 0.501, 0.999, "occupancy probability of a hit")                 \
    X(double, map_prob_miss, 0.35, 0.001, 0.499, "occupancy probability of a miss")               \
    X(double, map_clamp_min, 0.12, 0.001, 0.499, "lower clamp of the occupancy probability")      \
    X(double, map_clamp_max, 0.90, 0.501, 0.999, "upper clamp of the occupancy probability")      \
    X(double, map_prob_occupied, 0.80, 0.501, 0.999, "a voxel is occupied at or above this")      \
    X(double, map_min_range, 0.2, 0.0, 10.0, "readings nearer than this are invalid, m")          \
    X(double, map_max_range, 4.5, 0.1, 6.0, "hits beyond this only clear space up to it, m")      \
    X(int, map_pixel_skip, 4, 1, 32, "use every n-th pixel of a depth image in u and v")          \
    X(int, map_max_rays_per_frame, 0, 0, 1000000,                                                 \
      "ray budget per frame after merging; 0: the board's capacity (at most that)")               \
    X(double, map_inflation_radius, 0.35, 0.0, 1.0,                                               \
      "inflation: vehicle radius + half a voxel diagonal + tracking margin, m")                   \
    X(double, map_target_mask_margin, 0.3, 0.0, 5.0, "margin around the target's box, m")         \
    X(bool, map_target_mask_endpoints, false, 0, 1,                                               \
      "mask only readings ending on the target (its radius + margin), cleared to the endpoint")   \
    X(double, map_free_bubble_radius, 1.0, 0.0, 5.0, "known-free sphere at take-off, m")          \
    X(int, map_unknown_policy, 2, 0, 2,                                                           \
      "unknown space: 0 free, 1 occupied, 2 occupied near the vehicle only")                      \
    X(double, map_unknown_near_radius, 1.0, 0.0, 10.0,                                            \
      "policy 2: unknown within this distance of the vehicle is not free, m")                     \
    X(double, map_unknown_inflation_radius, 0.0, 0.0, 1.0,                                        \
      "policy 2: near unknown voxels also block cells within this distance, m")                   \
    X(bool, map_guard_hit_neighbours, false, 0, 1,                                                \
      "no miss this frame for the 26 neighbours of a voxel hit this frame")                       \
    X(bool, map_clear_footprint, true, 0, 1,                                                      \
      "unknown voxels inside the vehicle's body become free at each frame")                       \
    X(double, map_footprint_radius, 0.2, 0.0, 1.0,                                                \
      "body radius for map_clear_footprint (capped at the inflation radius), m")
