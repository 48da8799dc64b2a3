// Flight corridor (paper Sect. IV-B): axis-aligned free cubes grown along a path.
//
// Each cube starts as a free seed cube around a path point and grows face by face in
// `growth_step_m` steps, each face at most `max_growth_m` beyond the seed, while the added slab
// is free (OccupancyQuery::is_box_free, i.e. inflated free space); the faces the path leaves
// through grow first, so the cube reaches along the path before it widens. The next cube is
// seeded (half-size `overlap_m`) at the last path sample at least `overlap_m` inside the current
// cube, so consecutive cubes share the seed cube around their meeting point: positive volume,
// containing the point (the back-end's waypoint lives there). Where the path runs nearer an
// obstacle than that, the overlap halves, down to overlap_m / 4. A corridor that fits in one
// cube is split in two at the path's middle, so the back-end always gets two pieces or more.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

#include "base/static_vector.hpp"
#include "base/status.hpp"
#include "corridor/path_curve.hpp"
#include "map/occupancy_query.hpp"
#include "params/params.hpp"

namespace kestrel::corridor {

struct CorridorConfig {
    double max_growth_m = 0.5;
    double growth_step_m = 0.1;
    double overlap_m = 0.05;

    static CorridorConfig from_params(const Params& params);
    Status validate() const;
};

enum class CorridorStatus : std::uint8_t {
    kOk,
    kStartBlocked,  // no free seed cube at the path's start
    kBlocked,       // a cube cannot grow along the path (clearance under overlap_m / 4)
    kCapacity,      // more cubes needed than the output holds (the cubes so far are kept)
    kInvalidInput,
};

const char* to_string(CorridorStatus status);

// Where cube i and cube i + 1 meet: a path point inside both, with the path time there.
struct Meeting {
    Eigen::Vector3d point = Eigen::Vector3d::Zero();
    double time = 0.0;
};

struct CorridorStats {
    std::uint32_t cubes = 0;
    std::uint32_t box_checks = 0;  // is_box_free() calls
    std::uint32_t samples = 0;     // path positions evaluated
    bool split = false;            // one cube was split in two
};

// Fills cubes (>= 2 on success) and meetings (cubes - 1). Capacities are the vectors'.
CorridorStatus build_corridor(const map::OccupancyQuery& map, const PathCurve& path,
                              const CorridorConfig& config, IVector<Eigen::AlignedBox3d>& cubes,
                              IVector<Meeting>& meetings, CorridorStats& stats);

// Fixed-capacity storage for one corridor.
template <std::size_t MaxCubes>
struct Corridor {
    StaticVector<Eigen::AlignedBox3d, MaxCubes> cubes;
    StaticVector<Meeting, MaxCubes> meetings;
    CorridorStats stats;
    CorridorStatus status = CorridorStatus::kInvalidInput;

    CorridorStatus build(const map::OccupancyQuery& map, const PathCurve& path,
                         const CorridorConfig& config) {
        status = build_corridor(map, path, config, cubes, meetings, stats);
        return status;
    }
};

}  // namespace kestrel::corridor
