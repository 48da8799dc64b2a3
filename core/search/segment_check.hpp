// Feasibility of one path segment: collision samples at a spacing that never exceeds the check
// step (the map's resolution at most), and the exact maxima of |v| and |u| on the segment.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "map/occupancy_query.hpp"
#include "search/search_types.hpp"

namespace kestrel::search {

// Largest |v(t)| on [0, duration]: the endpoints and the real roots of d|v|^2/dt = 0 (a cubic).
double max_speed_on(const Segment& segment);
// Largest |u(t)| on [0, duration]: u is linear, so its norm peaks at an end.
double max_accel_on(const Segment& segment);

// True when the cube of half-size step/2 around every sample p(t_i), t_i = i * duration / n,
// i = 1..n, is free, where n puts the samples at most `step` apart given |v| <= speed_bound.
// Every point of the segment is within step/2 of a sample or of p(0), so the cubes (with p(0)'s,
// which the caller has checked as the previous segment's last sample) cover the whole segment:
// no voxel is skipped, corners included. Counts is_box_free() calls into `checks`.
bool segment_is_free(const map::OccupancyQuery& map, const Segment& segment, double speed_bound,
                     double step, std::uint32_t& checks);

// The free point nearest `p` on the grid p + step * (i, j, k) within `radius`; false if none.
// Ties go to the first offset in x-fastest order, so the answer is deterministic.
bool nearest_free_point(const map::OccupancyQuery& map, const Eigen::Vector3d& p, double step,
                        double radius, Eigen::Vector3d& out);

}  // namespace kestrel::search
