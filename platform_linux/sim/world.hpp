// Obstacle worlds for tests, benchmarks and the simulator: an axis-aligned arena (its walls,
// floor and ceiling are hard limits: leaving it counts as a collision) holding vertical
// cylinders and axis-aligned boxes, each spanning [z_min, z_max]. The seeded random forest is
// the paper's benchmark world: 20 x 20 x 3 m with 140 cylinders and square boxes (radius or half
// side 0.2-0.5 m, height 1.5-3 m) standing on the ground, a minimum gap keeping it traversable.
//
// The world is also an analytic map::OccupancyQuery: obstacles are inflated by the vehicle
// radius R exactly (the Minkowski sum with a sphere: rounded edges and corners, like the
// map's spherical inflation), z is kept in [bounds_min.z + R, bounds_max.z - R], and nothing
// outside the arena is free. is_box_free is exact for these shapes; both queries look only at
// the obstacles of a coarse 2-D bucket grid, which collision and rendering code reuse.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "map/occupancy_query.hpp"

namespace kestrel::sim {

enum class ObstacleShape : std::uint8_t { kCylinder, kBox };

struct Obstacle {
    ObstacleShape shape = ObstacleShape::kCylinder;
    Eigen::Vector2d center = Eigen::Vector2d::Zero();
    double radius = 0.3;                                         // cylinder radius
    Eigen::Vector2d half_size = Eigen::Vector2d::Constant(0.3);  // box half extents in x and y
    double z_min = 0.0;
    double z_max = 2.0;
};

// A segment no obstacle may come nearer than `clearance` to (e.g. a target's path).
struct KeepOut {
    Eigen::Vector2d a = Eigen::Vector2d::Zero();
    Eigen::Vector2d b = Eigen::Vector2d::Zero();
    double clearance = 0.5;
};

struct WorldConfig {
    Eigen::Vector3d bounds_min{-10.0, -10.0, 0.0};  // the arena; bounds_min.z is the ground
    Eigen::Vector3d bounds_max{10.0, 10.0, 3.0};
    // Random forest (World::generate only).
    int obstacle_count = 140;
    double radius_min = 0.2;  // cylinder radius or half side of a square box
    double radius_max = 0.5;
    double height_min = 1.5;  // above the ground
    double height_max = 3.0;
    double min_gap = 0.8;       // free distance between any two obstacles, m
    double box_fraction = 0.5;  // share of boxes among obstacles
    int max_tries = 200000;     // placement attempts before giving up (~140 fit at 0.8 m)
    Eigen::Vector2d start = Eigen::Vector2d::Zero();
    double start_clear_radius = 1.5;  // no obstacle nearer the start than this
    // Queries.
    double resolution = 0.1;   // reported as the map resolution
    double inflation = 0.3;    // vehicle radius
    double bucket_size = 1.0;  // query grid cell, m
};

class World final : public map::OccupancyQuery {
  public:
    // Places up to config.obstacle_count obstacles in at most config.max_tries attempts.
    static World generate(const WorldConfig& config, std::uint64_t seed,
                          const std::vector<KeepOut>& keep_out = {});
    // A hand-made world: any shapes, sizes and z ranges (obstacles may reach outside the arena).
    World(const WorldConfig& config, std::vector<Obstacle> obstacles);

    const WorldConfig& config() const { return config_; }
    const std::vector<Obstacle>& obstacles() const { return obstacles_; }
    int placed() const { return static_cast<int>(obstacles_.size()); }
    int tries_used() const { return tries_used_; }

    double resolution() const override { return config_.resolution; }
    Eigen::AlignedBox3d bounds() const override;  // the arena
    bool is_free(const Eigen::Vector3d& p) const override;
    bool is_box_free(const Eigen::AlignedBox3d& box) const override;

    // Horizontal distance from p to the nearest (uninflated) obstacle footprint, ignoring z;
    // large if none.
    double distance_2d(const Eigen::Vector2d& p) const;

    // The bucket grid over the arena's x-y extent: cell (ix, iy) covers
    // bounds_min.xy + [ix, ix + 1) x [iy, iy + 1) * bucket_size and lists every obstacle whose
    // footprint grown by config.inflation touches it (footprints outside the arena go to the
    // border cells). Indices from bucket_x/bucket_y are clamped into the grid.
    int buckets_x() const { return buckets_x_; }
    int buckets_y() const { return buckets_y_; }
    int bucket_x(double x) const;
    int bucket_y(double y) const;
    const std::uint32_t* bucket_begin(int ix, int iy) const {
        return bucket_items_.data() + bucket_start_[bucket_index(ix, iy)];
    }
    const std::uint32_t* bucket_end(int ix, int iy) const {
        return bucket_items_.data() + bucket_start_[bucket_index(ix, iy) + 1];
    }

  private:
    void build_buckets();
    std::size_t bucket_index(int ix, int iy) const {
        return static_cast<std::size_t>(iy) * static_cast<std::size_t>(buckets_x_) +
               static_cast<std::size_t>(ix);
    }

    WorldConfig config_;
    std::vector<Obstacle> obstacles_;
    int tries_used_ = 0;
    int buckets_x_ = 0;
    int buckets_y_ = 0;
    std::vector<std::uint32_t> bucket_start_;  // CSR: bucket b holds entries [start[b], start[b+1])
    std::vector<std::uint32_t> bucket_items_;
};

// The obstacle's x-y footprint extent (cylinder: radius in both axes; box: half_size).
Eigen::Vector2d footprint_half_extent(const Obstacle& o);

// 2-D distance between two obstacles' footprints, ignoring z (negative when they overlap).
double obstacle_gap(const Obstacle& a, const Obstacle& b);

}  // namespace kestrel::sim
